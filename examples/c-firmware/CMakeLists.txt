# A C program calling a kernel that leg-codegen writes at build time.
#
#   cargo install --path ../../leg-codegen     # or: cargo build --release -p leg-codegen
#   cmake -S . -B build && cmake --build build && ./build/leg_demo
#
# The kernel is regenerated whenever the spec (or the generator) changes. For the Cortex-M4F,
# the same kernel sources with the toolchain file beside this one (compile only: no startup
# code or linker script here):
#
#   cmake -S . -B build-m4 -DCMAKE_TOOLCHAIN_FILE=cortex-m4f.cmake && cmake --build build-m4
cmake_minimum_required(VERSION 3.16)
project(leg_c_firmware C)

if(NOT CMAKE_BUILD_TYPE)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)

find_program(LEG_CODEGEN leg-codegen
    HINTS ${CMAKE_CURRENT_SOURCE_DIR}/../../target/release
    DOC "the leg-codegen command line"
    REQUIRED)
set(LEG_SPEC ${CMAKE_CURRENT_SOURCE_DIR}/../../specs/wright1999.yaml CACHE FILEPATH "the leg's spec")

set(GENERATED ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_custom_command(
    OUTPUT ${GENERATED}/leg.h ${GENERATED}/leg.c
    COMMAND ${LEG_CODEGEN} generate ${LEG_SPEC} --derived --lang c --prefix leg -o ${GENERATED}
    DEPENDS ${LEG_SPEC} ${LEG_CODEGEN}
    COMMENT "leg-codegen: the C kernel of ${LEG_SPEC}"
    VERBATIM)

# The kernel: freestanding C99, so every target builds it alike. Without contraction it
# computes the Rust kernel's bits; one function per section, so a firmware link keeps only
# what it calls.
add_library(leg_kernel STATIC ${GENERATED}/leg.c)
target_include_directories(leg_kernel PUBLIC ${GENERATED})
target_compile_options(leg_kernel PRIVATE -Wall -Wextra -Wpedantic -Werror -ffp-contract=off -ffunction-sections -fdata-sections)

if(NOT CMAKE_CROSSCOMPILING)
    add_executable(leg_demo main.c)
    target_compile_options(leg_demo PRIVATE -Wall -Wextra -Wpedantic -Werror)
    target_link_libraries(leg_demo leg_kernel)
endif()
