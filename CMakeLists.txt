cmake_minimum_required(VERSION 3.25)
project(kumite VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

option(KUMITE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(KUMITE_WERROR "Treat warnings as errors" OFF)
option(KUMITE_BUILD_CLIENT "Build the SFML client" ON)
option(KUMITE_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(KUMITE_DRIFT "TEST BUILD, never shipped: FMA contraction and -march=native, so peers drift (kumite-desync cross-build)" OFF)

find_package(PkgConfig REQUIRED)
# Bullet's float64 build: the simulation is double precision end to end.
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
find_package(Threads REQUIRED)
# Every --json file is written through nlohmann-json (Debian's nlohmann-json3-dev, header only):
# always valid JSON, strings escaped, doubles in their shortest form that reads back exactly.
find_package(nlohmann_json 3 REQUIRED)

# Flags every Kumite target gets. -ffp-contract=off because fused multiply-adds
# change the last bits of results and the simulation must be bit-for-bit
# reproducible (DESIGN.md, determinism contract); never -ffast-math.
add_library(kumite_options INTERFACE)
target_compile_features(kumite_options INTERFACE cxx_std_20)
target_compile_options(kumite_options INTERFACE
  -ffp-contract=off -fno-fast-math
  # $<GNU:...>: warnings only GCC knows (clang, used for the fuzz targets, would warn about them).
  -Wall -Wextra -Wpedantic -Wshadow $<$<CXX_COMPILER_ID:GNU>:-Wconversion-null> -Wnon-virtual-dtor
  -Wold-style-cast -Wcast-align -Woverloaded-virtual
  -Wimplicit-fallthrough -Wmisleading-indentation $<$<CXX_COMPILER_ID:GNU>:-Wduplicated-cond> $<$<CXX_COMPILER_ID:GNU>:-Wlogical-op>)
if(KUMITE_WERROR)
  target_compile_options(kumite_options INTERFACE -Werror)
endif()
if(KUMITE_SANITIZE)
  target_compile_options(kumite_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(kumite_options INTERFACE -fsanitize=address,undefined)
endif()
# The drifting build breaks the determinism contract on purpose: fused multiply-adds and
# this CPU's instruction set change the last bits of the physics, so its peers drift from a
# normal build's and kumite-desync can prove that hash checks and snapshots repair real
# floating-point drift on one machine. A test build only: never install or ship it.
if(KUMITE_DRIFT)
  message(WARNING "KUMITE_DRIFT: a drifting TEST build (-ffp-contract=fast -march=native); never ship it")
  target_compile_options(kumite_options INTERFACE -ffp-contract=fast -march=native)
  target_compile_definitions(kumite_options INTERFACE KUMITE_DRIFTING_BUILD=1)
endif()
target_include_directories(kumite_options INTERFACE ${PROJECT_SOURCE_DIR}/include)
target_compile_definitions(kumite_options INTERFACE KUMITE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

# Internal headers are included by folder ("net/wire.h", "game/lockstep.h", "client/hud.h"),
# from the project root and src/. Only include/ is public: a target that includes internal
# headers links this PRIVATE, so the two roots never leak to the targets that use it.
add_library(kumite_internal INTERFACE)
target_include_directories(kumite_internal INTERFACE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)

add_subdirectory(src/version)
add_subdirectory(src/sim)
add_subdirectory(src/command_line)
add_subdirectory(src/control)
add_subdirectory(src/game)
add_subdirectory(net)
if(KUMITE_BUILD_CLIENT)
  add_subdirectory(src/client)
endif()
add_subdirectory(src/app)
add_subdirectory(tools)
add_subdirectory(tools/packaging)

enable_testing()
add_subdirectory(tests)
