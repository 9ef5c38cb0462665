# Symbolizer: symbolic model-free task planning with VLMs, as gRPC services.
cmake_minimum_required(VERSION 3.25)
project(symbolizer VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SYMBOLIZER_WERROR "Treat warnings as errors" ON)
option(SYMBOLIZER_WITH_GRPC "Build protos, services, clients and CLI" ON)
option(SYMBOLIZER_WITH_BULLET "Build the Bullet physics worlds" ON)
option(SYMBOLIZER_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SYMBOLIZER_FUZZ "Link tests/fuzz/ targets with libFuzzer (clang; scripts/fuzz.sh)" OFF)

add_compile_options(-Wall -Wextra)
if(SYMBOLIZER_WERROR)
  add_compile_options(-Werror)
endif()

find_package(absl REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
find_package(CURL REQUIRED)
find_package(PkgConfig REQUIRED)
if(SYMBOLIZER_WITH_BULLET)
  pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet)
endif()
if(SYMBOLIZER_WITH_GRPC)
  find_package(Protobuf REQUIRED)
  find_package(gRPC CONFIG REQUIRED)
  find_package(prometheus-cpp CONFIG REQUIRED)
endif()
if(SYMBOLIZER_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
endif()

# symbolizer_embed_files(...): data files built into a library (cmake/Embed.cmake).
include(${PROJECT_SOURCE_DIR}/cmake/Embed.cmake)

# Every target sees the repository root, so includes name their module: "core/task/atom.h".
include_directories(${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})

# Where the development data lives; tests read it through this definition.
set(SYMBOLIZER_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH "shared/ folder with data and docs")

# symbolizer_test(NAME name SRCS ... DEPS ... [LABELS ...]): one GoogleTest binary, registered with ctest.
function(symbolizer_test)
  cmake_parse_arguments(T "" "NAME;TIMEOUT" "SRCS;DEPS;LABELS" ${ARGN})
  add_executable(${T_NAME} ${T_SRCS})
  target_link_libraries(${T_NAME} PRIVATE ${T_DEPS} GTest::gtest GTest::gmock GTest::gtest_main)
  target_compile_definitions(${T_NAME} PRIVATE
    SYMBOLIZER_SHARED_DIR="${SYMBOLIZER_SHARED_DIR}"
    SYMBOLIZER_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SYMBOLIZER_BINARY_DIR="${PROJECT_BINARY_DIR}")
  add_test(NAME ${T_NAME} COMMAND ${T_NAME})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 600)
  endif()
  set_tests_properties(${T_NAME} PROPERTIES TIMEOUT ${T_TIMEOUT} LABELS "${T_LABELS}")
endfunction()

# Layers, in dependency order. A folder joins the build when it has a CMakeLists.txt.
foreach(dir core sim proto server client bench)
  if(EXISTS ${PROJECT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
if(SYMBOLIZER_BUILD_TESTS AND EXISTS ${PROJECT_SOURCE_DIR}/tests/CMakeLists.txt)
  add_subdirectory(tests)
endif()
