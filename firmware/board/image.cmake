# Turning an executable target into a firmware image: linker script, link map, the heap/exception link guard,
# .bin/.hex, the size report and the map check. Cross builds only.

# Any reference to these makes the link fail ("undefined reference to __wrap_malloc"): the wrappers are never
# defined. 32-bit names of operator new/delete: _Znwj = new(unsigned), _ZdlPv = delete(void*), ...
set(DIFFBOT_LINK_GUARD_SYMBOLS
    malloc free calloc realloc memalign _malloc_r _free_r _calloc_r _realloc_r _memalign_r _sbrk _sbrk_r sbrk
    _Znwj _Znaj _ZnwjRKSt9nothrow_t _ZnajRKSt9nothrow_t _ZdlPv _ZdaPv _ZdlPvj _ZdaPvj
    __cxa_allocate_exception __cxa_throw __cxa_rethrow __cxa_begin_catch _Unwind_Resume)
list(JOIN DIFFBOT_LINK_GUARD_SYMBOLS ",--wrap=" _diffbot_wrap)
set(DIFFBOT_LINK_GUARD "-Wl,--wrap=${_diffbot_wrap}" CACHE INTERNAL "the heap and exception link guard")

# Images are optimised for speed: the controller step at -Os costs 3.2x the instructions of -O3 (and -O2
# 1.25x) on the Cortex-M4F, measured with the emulated image; -O3 still fits the flash budget. The preset's
# MinSizeRel applies to everything else.
set(DIFFBOT_IMAGE_OPTIMIZATION -O3 CACHE STRING "optimisation flags of the firmware images' own code")

# Cached: images are also defined outside firmware/board (the rig in sim/emulated_mcu).
set(DIFFBOT_BOARD_COMMON_DIR ${CMAKE_CURRENT_LIST_DIR}/common CACHE INTERNAL "firmware/board/common")

# diffbot_add_image(<target> LINKER_SCRIPT <file> [NO_STDIO])
#   NO_STDIO: the map check also rejects newlib's stdio (printf, puts, FILE streams).
# The .map, .bin, .hex and .size.txt files go next to the ELF (the build tree's bin/), so tests, scripts and
# docs find every image in one place whichever folder defines it.
function(diffbot_add_image target)
  cmake_parse_arguments(ARG "NO_STDIO" "LINKER_SCRIPT" "" ${ARGN})
  set(out $<TARGET_FILE_DIR:${target}>/${target})
  target_link_options(${target} PRIVATE
    -T${ARG_LINKER_SCRIPT} -L${DIFFBOT_BOARD_COMMON_DIR} -Wl,-Map=${out}.map -Wl,--cref -Wl,--print-memory-usage
    ${DIFFBOT_LINK_GUARD})
  set_target_properties(${target} PROPERTIES LINK_DEPENDS "${ARG_LINKER_SCRIPT};${DIFFBOT_BOARD_COMMON_DIR}/sections.ld")
  set(stdio_flag OFF)
  if(ARG_NO_STDIO)
    set(stdio_flag ON)
  endif()
  add_custom_command(TARGET ${target} POST_BUILD
    COMMAND ${CMAKE_OBJCOPY} -O binary $<TARGET_FILE:${target}> ${out}.bin
    COMMAND ${CMAKE_OBJCOPY} -O ihex $<TARGET_FILE:${target}> ${out}.hex
    COMMAND ${CMAKE_COMMAND} -DMAP=${out}.map -DNO_STDIO=${stdio_flag}
            -P ${DIFFBOT_BOARD_COMMON_DIR}/check_link_map.cmake
    COMMAND ${CMAKE_SIZE} $<TARGET_FILE:${target}>
    COMMAND ${CMAKE_SIZE} $<TARGET_FILE:${target}> > ${out}.size.txt
    COMMENT "image ${target}: .bin, .hex, map check, size"
    VERBATIM)
endfunction()
