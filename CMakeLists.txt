cmake_minimum_required(VERSION 3.18)
project(tpot_core VERSION 0.1.0 LANGUAGES CXX)

# The soccer core: C++17 inside, a plain C ABI outside (csrc/include/tpot/tpot.h), loaded from Python
# with ctypes. Box2D 2.4 comes from Debian (apt-get install libbox2d-dev).
option(TPOT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_CXX_VISIBILITY_PRESET hidden)
set(CMAKE_VISIBILITY_INLINES_HIDDEN ON)

find_package(box2d 2.4 REQUIRED)

# The core is four units, each an object library with only the include directories it may use:
#   common   the rules everyone knows (maths, parameters, pitch, kick model, team sheets)
#   server   the true state: physics, referee, trainer (server/), and the senses that read it (senses/)
#   players  world models, skills, team policies, decisions, outcome records, kick features: built from
#            sensations only -- the server's headers are not on its include path (tests/test_structure.py)
#   the shared library: the match that joins them, the drills (trainer clients) and the C ABI
set(TPOT_SRC ${CMAKE_CURRENT_SOURCE_DIR}/csrc/src)
set(TPOT_INCLUDE ${CMAKE_CURRENT_SOURCE_DIR}/csrc/include)
set(TPOT_PLAYERS_INCLUDES ${TPOT_INCLUDE} ${TPOT_SRC}/common ${TPOT_SRC}/senses ${TPOT_SRC}/players)
set(TPOT_SERVER_INCLUDES ${TPOT_INCLUDE} ${TPOT_SRC}/common ${TPOT_SRC}/senses ${TPOT_SRC}/server)
# -ffp-contract=off: no fused multiply-adds, so the golden hashes do not depend on the compiler's choice;
# -fno-math-errno lets sqrt compile to one instruction (results are unchanged).
set(TPOT_CXX_OPTIONS -Wall -Wextra -Wno-unused-parameter -ffp-contract=off -fno-math-errno)
if(TPOT_SANITIZE)
  list(APPEND TPOT_CXX_OPTIONS -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
endif()

add_library(tpot_common OBJECT csrc/src/common/params.cpp csrc/src/common/team_def.cpp)
target_include_directories(tpot_common PRIVATE ${TPOT_INCLUDE} ${TPOT_SRC}/common)

add_library(tpot_server OBJECT
  csrc/src/server/box2d_timers.cpp
  csrc/src/server/floor.cpp
  csrc/src/server/physics.cpp
  csrc/src/server/referee.cpp
  csrc/src/server/trainer.cpp
  csrc/src/senses/perception.cpp)
target_include_directories(tpot_server PRIVATE ${TPOT_SERVER_INCLUDES})
target_link_libraries(tpot_server PRIVATE box2d::box2d)

add_library(tpot_players OBJECT
  csrc/src/players/features.cpp
  csrc/src/players/outcomes.cpp
  csrc/src/players/skills.cpp
  csrc/src/players/teams.cpp
  csrc/src/players/think.cpp
  csrc/src/players/world_model.cpp)
target_include_directories(tpot_players PRIVATE ${TPOT_PLAYERS_INCLUDES})

# The real server's side (rcss/: rcssserver's messages, self-localisation, commands as text) and the game
# that drives the players on it: built, like players/, without the core's server on the include path.
set(TPOT_RCSS_INCLUDES ${TPOT_PLAYERS_INCLUDES} ${TPOT_SRC})
add_library(tpot_rcss OBJECT
  csrc/src/rcss/commands.cpp
  csrc/src/rcss/localise.cpp
  csrc/src/rcss/parse.cpp
  csrc/src/rcss/server_params.cpp
  csrc/src/rcss_api.cpp
  csrc/src/rcss_game.cpp)
target_include_directories(tpot_rcss PRIVATE ${TPOT_RCSS_INCLUDES})

add_library(tpot_core SHARED
  csrc/src/abi_tables.cpp
  csrc/src/api.cpp
  csrc/src/control.cpp
  csrc/src/drills.cpp
  csrc/src/match.cpp
  $<TARGET_OBJECTS:tpot_common>
  $<TARGET_OBJECTS:tpot_server>
  $<TARGET_OBJECTS:tpot_players>
  $<TARGET_OBJECTS:tpot_rcss>)
target_include_directories(tpot_core PUBLIC ${TPOT_INCLUDE})
target_include_directories(tpot_core PRIVATE ${TPOT_SERVER_INCLUDES} ${TPOT_SRC}/players)
target_link_libraries(tpot_core PRIVATE box2d::box2d)
# Link-time optimisation lets the players' skills, the senses and the match inline across the units'
# files, as they did when they were one file (results are unchanged: the golden hashes).
include(CheckIPOSupported)
check_ipo_supported(RESULT TPOT_IPO LANGUAGES CXX)
foreach(t tpot_common tpot_server tpot_players tpot_rcss tpot_core)
  set_target_properties(${t} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_compile_options(${t} PRIVATE ${TPOT_CXX_OPTIONS})
  if(TPOT_IPO AND NOT TPOT_SANITIZE)
    set_target_properties(${t} PROPERTIES INTERPROCEDURAL_OPTIMIZATION ON)
  endif()
endforeach()
target_compile_definitions(tpot_core PRIVATE TPOT_VERSION="${PROJECT_VERSION}")
set_target_properties(tpot_core PROPERTIES OUTPUT_NAME tpot_core)
if(TPOT_SANITIZE)
  target_link_options(tpot_core PRIVATE -fsanitize=address,undefined)
endif()

if(SKBUILD)
  install(TARGETS tpot_core LIBRARY DESTINATION tpot)
else()
  # A plain CMake build (development, sanitizers) drops the library where tpot/_core.py looks first.
  option(TPOT_COPY_TO_SOURCE "Copy the built library into the source tree's tpot/ package" ON)
  if(TPOT_COPY_TO_SOURCE)
    add_custom_command(TARGET tpot_core POST_BUILD
      COMMAND ${CMAKE_COMMAND} -E copy $<TARGET_FILE:tpot_core> ${CMAKE_CURRENT_SOURCE_DIR}/tpot/)
  endif()
endif()
