# kumite_net: the wire format (wire.h), HOST[:PORT] parsing (endpoint.h) and the ENet
# transport (transport.h). Its headers are included as "net/wire.h": targets that include
# them link kumite_internal (the project root as a private include folder).
if(NOT TARGET PkgConfig::ENET)
  pkg_check_modules(ENET REQUIRED IMPORTED_TARGET GLOBAL libenet)
endif()

add_library(kumite_net STATIC
  endpoint.cpp
  transport.cpp
  wire.cpp)
target_link_libraries(kumite_net PUBLIC kumite_sim kumite_options PkgConfig::ENET PRIVATE kumite_internal)
