# kumite_net: the wire format (wire.h), HOST[:PORT] parsing (endpoint.h), the ENet
# transport (transport.h), the lockstep bookkeeping (lockstep.h), the per-connection
# channels over them (channel.h) and the ways a peer behind a home router becomes
# reachable: port mapping (port_mapping.h), STUN (stun.h), match codes (match_code.h) and
# hole punching (hole_punch.h), pumped together by rendezvous.h. It depends on the sim layer
# only. Its headers are included as "net/wire.h": targets that include them link
# kumite_internal (the project root as a private include folder).
if(NOT TARGET PkgConfig::ENET)
  pkg_check_modules(ENET REQUIRED IMPORTED_TARGET GLOBAL libenet)
endif()
# UPnP IGD and NAT-PMP clients (Debian's libminiupnpc-dev, libnatpmp-dev); libnatpmp ships
# no pkg-config file.
pkg_check_modules(MINIUPNPC REQUIRED IMPORTED_TARGET miniupnpc)
find_path(NATPMP_INCLUDE_DIR natpmp.h REQUIRED)
find_library(NATPMP_LIBRARY natpmp REQUIRED)

add_library(kumite_net STATIC
  channel.cpp
  datagram.cpp
  endpoint.cpp
  hole_punch.cpp
  lockstep.cpp
  match_code.cpp
  port_mapping.cpp
  rendezvous.cpp
  stun.cpp
  spectator_channel.cpp
  transport.cpp
  wire.cpp)
target_link_libraries(kumite_net PUBLIC kumite_sim kumite_options PkgConfig::ENET
  PRIVATE kumite_internal PkgConfig::MINIUPNPC ${NATPMP_LIBRARY} Threads::Threads)
target_include_directories(kumite_net PRIVATE ${NATPMP_INCLUDE_DIR})
