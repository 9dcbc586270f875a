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

add_library(tpot_core SHARED
  csrc/src/api.cpp
  csrc/src/control.cpp
  csrc/src/drills.cpp
  csrc/src/match.cpp
  csrc/src/common/params.cpp
  csrc/src/players/features.cpp
  csrc/src/players/think.cpp
  csrc/src/senses/perception.cpp
  csrc/src/server/floor.cpp
  csrc/src/server/physics.cpp
  csrc/src/server/referee.cpp)
target_include_directories(tpot_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/csrc/include)
target_include_directories(tpot_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/csrc/src
                           ${CMAKE_CURRENT_SOURCE_DIR}/csrc/src/common ${CMAKE_CURRENT_SOURCE_DIR}/csrc/src/players)
target_link_libraries(tpot_core PRIVATE box2d::box2d)
target_compile_definitions(tpot_core PRIVATE TPOT_VERSION="${PROJECT_VERSION}")
# -ffp-contract=off: no fused multiply-adds, so the golden hashes do not depend on the compiler's choice;
# -fno-math-errno lets sqrt compile to one instruction (results are unchanged).
target_compile_options(tpot_core PRIVATE -Wall -Wextra -Wno-unused-parameter -ffp-contract=off -fno-math-errno)
set_target_properties(tpot_core PROPERTIES OUTPUT_NAME tpot_core)
if(TPOT_SANITIZE)
  target_compile_options(tpot_core PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer
                         -fno-sanitize-recover=undefined)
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
