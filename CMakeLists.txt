cmake_minimum_required(VERSION 3.18)
project(viomc VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

option(VIOMC_BUILD_TESTS "Build the GoogleTest suite" ON)
option(VIOMC_BUILD_BENCH "Build the Google Benchmark programs" ON)
set(VIOMC_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined")

add_compile_options(-Wall -Wextra)
if(VIOMC_SANITIZE)
  add_compile_options(-fsanitize=${VIOMC_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${VIOMC_SANITIZE})
  # Under AddressSanitizer Eigen uses its own aligned malloc (it checks __SANITIZE_ADDRESS__), as
  # it does with AVX below; the uninstrumented Ceres keeps glibc's. The one place where matrices
  # cross (ceres::GradientChecker's ProbeResults) is kept on Ceres' side by the tests.
endif()

# AVX2 + FMA for the dense linear algebra when the build machine has them (x86-64-v3): the EKF's
# covariance downdate runs ~3.5x faster than on the SSE2 baseline (the README benchmark table).
# Debian's Ceres is built for the baseline with Eigen's 16-byte alignment,
# and Eigen objects cross its interface, so Eigen's alignment stays at 16 bytes here too (it then
# uses unaligned AVX loads). Results are bit-reproducible per build; a build with another ISA
# level rounds differently in the last bits. -DVIOMC_ISA=baseline turns it off.
set(VIOMC_ISA "auto" CACHE STRING "auto (AVX2+FMA when the build CPU has them), avx2 or baseline")
if(VIOMC_ISA STREQUAL "auto")
  include(CheckCXXSourceRuns)
  set(CMAKE_REQUIRED_FLAGS "-mavx2 -mfma")
  check_cxx_source_runs("int main() { __builtin_cpu_init();
    return __builtin_cpu_supports(\"avx2\") && __builtin_cpu_supports(\"fma\") ? 0 : 1; }"
    VIOMC_CPU_HAS_AVX2_FMA)
  unset(CMAKE_REQUIRED_FLAGS)
  if(VIOMC_CPU_HAS_AVX2_FMA)
    set(VIOMC_ISA_RESOLVED avx2)
  else()
    set(VIOMC_ISA_RESOLVED baseline)
  endif()
else()
  set(VIOMC_ISA_RESOLVED ${VIOMC_ISA})
endif()
if(VIOMC_ISA_RESOLVED STREQUAL "avx2")
  add_compile_options(-mavx2 -mfma)
  add_compile_definitions(EIGEN_MAX_ALIGN_BYTES=16 EIGEN_MAX_STATIC_ALIGN_BYTES=16)
  # Eigen's heap blocks still follow the AVX packet (32 bytes: its own aligned malloc, which keeps
  # the original pointer before the block), while Ceres' come from plain malloc: a dynamic matrix
  # must be freed on the side that allocated it. Only ceres::GradientChecker's ProbeResults cross
  # (tests/estimators/factors/factor_testing.h deals with it).
elseif(NOT VIOMC_ISA_RESOLVED STREQUAL "baseline")
  message(FATAL_ERROR "VIOMC_ISA must be auto, avx2 or baseline, not '${VIOMC_ISA}'")
endif()
message(STATUS "viomc instruction set: ${VIOMC_ISA_RESOLVED}")

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Threads REQUIRED)

# The program version and, when known, the git commit, for manifests.
execute_process(COMMAND git rev-parse --short=12 HEAD
                WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE VIOMC_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET)

add_subdirectory(core)
add_subdirectory(simulation)
add_subdirectory(evaluation)
add_subdirectory(estimators)
add_subdirectory(experiments)
if(VIOMC_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(VIOMC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
