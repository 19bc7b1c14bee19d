// Linked into every executable of a HAIRVK_SANITIZE build
// (tests/sanitizer/sanitize.cmake): the sanitizers' options, and the Vulkan
// libraries kept mapped so that leak reports can name them.
#include <dlfcn.h>

#include <initializer_list>

// Defaults for every run (ctest, the hairvk processes the CLI tests start, a
// run by hand); ASAN_OPTIONS, LSAN_OPTIONS and UBSAN_OPTIONS still override
// them. UB already aborts (-fno-sanitize-recover).
extern "C" const char* __asan_default_options() { return "detect_leaks=1:check_initialization_order=1"; }
extern "C" const char* __lsan_default_options() { return "suppressions=" HAIRVK_LSAN_SUPPRESSIONS ":print_suppressions=0"; }
extern "C" const char* __ubsan_default_options() { return "print_stacktrace=1"; }

namespace {

// The Vulkan loader unloads the driver and the layers when an instance is
// destroyed, and LeakSanitizer, at exit, can then no longer name the library
// a leak came from ("<unknown module>"), so lsan.supp could not match it.
// Opened here before main with RTLD_NODELETE, they stay mapped. RTLD_LOCAL
// keeps their symbols out of the global scope, where hairvk's vk* function
// pointers would interpose the layers' vk* functions. A library that is not
// installed is skipped: its leaks then fail the tests unsuppressed.
struct KeepVulkanLibrariesMapped {
  KeepVulkanLibrariesMapped() {
    for (const char* library :
         {"libvulkan_lvp.so", "libVkLayer_khronos_validation.so", "libVkLayer_MESA_device_select.so"})
      dlopen(library, RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE);
  }
} keepVulkanLibrariesMapped;

}  // namespace
