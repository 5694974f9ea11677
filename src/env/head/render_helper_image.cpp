// The render process's executable (render_helper.cpp, built first), embedded in the library so that an
// installed library, a Python module or a test binary can start it without finding a file.
#include "render_helper_image.hpp"

#ifndef ANV1_RENDER_HELPER_FILE
#error "ANV1_RENDER_HELPER_FILE must name the built anv1-render executable"
#endif

// The file's bytes between two hidden labels in read-only data.
asm(".section .rodata\n"
    ".balign 64\n"
    ".hidden anv1_render_helper_begin\n"
    ".globl anv1_render_helper_begin\n"
    "anv1_render_helper_begin:\n"
    ".incbin \"" ANV1_RENDER_HELPER_FILE "\"\n"
    ".hidden anv1_render_helper_end\n"
    ".globl anv1_render_helper_end\n"
    "anv1_render_helper_end:\n"
    ".previous\n");

extern "C" const unsigned char anv1_render_helper_begin[] __attribute__((visibility("hidden")));
extern "C" const unsigned char anv1_render_helper_end[] __attribute__((visibility("hidden")));

namespace anv1::head_detail {

RenderHelperImage render_helper_image() {
  return {anv1_render_helper_begin, static_cast<std::size_t>(anv1_render_helper_end - anv1_render_helper_begin)};
}

}  // namespace anv1::head_detail
