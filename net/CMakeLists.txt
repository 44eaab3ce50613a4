# kumite_net: the wire format (wire.h), HOST[:PORT] parsing (endpoint.h), the ENet
# transport (transport.h), the lockstep bookkeeping (lockstep.h) and the per-connection
# channels over them (channel.h). It depends on the sim layer only. Its headers are included
# as "net/wire.h", hence the include directory one level up.
if(NOT TARGET PkgConfig::ENET)
  pkg_check_modules(ENET REQUIRED IMPORTED_TARGET GLOBAL libenet)
endif()

add_library(kumite_net STATIC
  channel.cpp
  endpoint.cpp
  lockstep.cpp
  transport.cpp
  wire.cpp)
target_link_libraries(kumite_net PUBLIC kumite_sim kumite_options PkgConfig::ENET)
target_include_directories(kumite_net PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
