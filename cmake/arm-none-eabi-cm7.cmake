# Toolchain: Cortex-M7 with double-precision FPU (fpv5-d16, hard float),
# arm-none-eabi-gcc 12 from Debian (gcc-arm-none-eabi, libnewlib-arm-none-eabi,
# libstdc++-arm-none-eabi-newlib), newlib-nano, no exceptions, no RTTI.
#
#   cmake -S . -B build-m7 -DCMAKE_TOOLCHAIN_FILE=cmake/arm-none-eabi-cm7.cmake
#
# The host build drives this automatically (firmware/mcu, UAV_BUILD_MCU=ON).
# Project-wide flags (-ffp-contract=off, EIGEN_DONT_VECTORIZE, warnings) come
# from cmake/UavCommon.cmake as on the host, so host and target compute the
# same IEEE double results.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR cortex-m7)

set(UAV_MCU_TRIPLE arm-none-eabi)
find_program(UAV_MCU_GCC ${UAV_MCU_TRIPLE}-gcc)
find_program(UAV_MCU_GXX ${UAV_MCU_TRIPLE}-g++)
if(NOT UAV_MCU_GCC OR NOT UAV_MCU_GXX)
  message(FATAL_ERROR "arm-none-eabi-cm7.cmake: arm-none-eabi-gcc/g++ not found "
                      "(apt-get install gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib)")
endif()
set(CMAKE_C_COMPILER ${UAV_MCU_GCC})
set(CMAKE_CXX_COMPILER ${UAV_MCU_GXX})
set(CMAKE_ASM_COMPILER ${UAV_MCU_GCC})
find_program(CMAKE_OBJCOPY ${UAV_MCU_TRIPLE}-objcopy)
find_program(CMAKE_SIZE ${UAV_MCU_TRIPLE}-size)
find_program(CMAKE_NM ${UAV_MCU_TRIPLE}-nm)

# Compiler checks cannot link a bare-metal executable without our startup.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

# Used by firmware/mcu to name the ABI in reports.
set(UAV_MCU_CPU_FLAGS -mcpu=cortex-m7 -mthumb -mfpu=fpv5-d16 -mfloat-abi=hard)
string(REPLACE ";" " " _uav_cpu "${UAV_MCU_CPU_FLAGS}")

# -fno-math-errno: sqrt becomes the vsqrt.f64 instruction (correctly rounded,
#   like the host's sqrtsd) with no errno call-out into newlib.
# -Wno-psabi: GCC notes an AAPCS change of GCC 7.1 for every std::span by
#   value; irrelevant, everything here is built by one compiler.
# EIGEN_NO_DEBUG: otherwise a surviving eigen_assert pulls in __assert_func,
#   fiprintf, newlib stdio and _malloc_r (seen in the first cross build of
#   the project: the image then needs an allocator).
set(_uav_common "${_uav_cpu} -ffunction-sections -fdata-sections -fno-math-errno")
set(CMAKE_C_FLAGS_INIT "${_uav_common}")
set(CMAKE_CXX_FLAGS_INIT "${_uav_common} -fno-exceptions -fno-rtti -fno-threadsafe-statics -fno-use-cxa-atexit -DEIGEN_NO_DEBUG -Wno-psabi")
set(CMAKE_ASM_FLAGS_INIT "${_uav_cpu}")
# Our own startup (firmware/mcu/board) replaces crt0: -nostartfiles.
set(CMAKE_EXE_LINKER_FLAGS_INIT "${_uav_cpu} --specs=nano.specs -nostartfiles -Wl,--gc-sections")

# Programs come from the host; libraries and headers from the toolchain.
# Packages: Eigen is header-only and architecture-independent, so its host
# CMake package is used as is (BOTH).
set(CMAKE_FIND_ROOT_PATH /usr/lib/${UAV_MCU_TRIPLE})
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)

# ctest in a direct cross build runs images in QEMU (guest exit status = result).
find_program(UAV_QEMU_SYSTEM_ARM qemu-system-arm)
if(UAV_QEMU_SYSTEM_ARM)
  set(CMAKE_CROSSCOMPILING_EMULATOR ${UAV_QEMU_SYSTEM_ARM} -M mps2-an500 -icount shift=0,sleep=off
      -semihosting-config enable=on,target=native -nographic -monitor none -serial none -kernel)
endif()
