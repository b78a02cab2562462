# Warning sets. Firmware code gets the strict set on every target it builds for.
# -Werror only with DIFFBOT_WERROR: CI and the presets it uses turn it on for Debian 12's gcc 12 and clang 14;
# other compilers warn differently, so a plain configure only warns.
option(DIFFBOT_WERROR "Treat compiler warnings as errors" OFF)

set(DIFFBOT_FIRMWARE_WARNINGS
    -Wall -Wextra -Wpedantic -Wconversion -Wsign-conversion -Wdouble-promotion -Wshadow)
set(DIFFBOT_HOST_WARNINGS -Wall -Wextra -Wpedantic -Wshadow)
if(DIFFBOT_WERROR)
  list(APPEND DIFFBOT_FIRMWARE_WARNINGS -Werror)
  list(APPEND DIFFBOT_HOST_WARNINGS -Werror)
endif()

# Eigen's own headers trip -Wconversion in a few places; they are included as system headers (see DiffbotEigen).
function(diffbot_firmware_warnings target)
  target_compile_options(${target} PRIVATE ${DIFFBOT_FIRMWARE_WARNINGS})
endfunction()

function(diffbot_host_warnings target)
  target_compile_options(${target} PRIVATE ${DIFFBOT_HOST_WARNINGS})
endfunction()
