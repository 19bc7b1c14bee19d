# hairvk preview (docs/preview.md): GLFW for the window, Dear ImGui
# (libimgui-dev) for the panel. Debian's libimgui.a has its Vulkan backend
# built against Vulkan prototypes, whose names are hairvk's function
# pointers here (host/vk/loader.h), so the backend is compiled from the
# source the package ships, with VK_NO_PROTOTYPES, into hairvk_preview's
# archive, which the linker searches before libimgui.a: the archive's copy
# is never pulled in.
find_package(glfw3 3.3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)  # with stb, which its font atlas uses
find_file(IMGUI_VULKAN_BACKEND_SOURCE imgui_impl_vulkan.cpp
          PATHS /usr/share/doc/libimgui-dev/examples/backends NO_DEFAULT_PATH REQUIRED)

add_library(hairvk_imgui_vulkan OBJECT ${IMGUI_VULKAN_BACKEND_SOURCE})
target_include_directories(hairvk_imgui_vulkan PUBLIC ${IMGUI_INCLUDEDIR}/backends)
target_compile_definitions(hairvk_imgui_vulkan PUBLIC VK_NO_PROTOTYPES IMGUI_IMPL_VULKAN_NO_PROTOTYPES)
target_compile_options(hairvk_imgui_vulkan PRIVATE -w)  # a dependency's source: its warnings are not ours
target_link_libraries(hairvk_imgui_vulkan PUBLIC Vulkan::Headers PkgConfig::IMGUI)

add_library(hairvk_preview STATIC
  host/preview/look_dev.cpp
  host/preview/orbit_camera.cpp
  host/preview/panel.cpp
  host/preview/pass_preview.cpp
  host/preview/preview_window.cpp
)
target_link_libraries(hairvk_preview PUBLIC hairvk_core hairvk_imgui_vulkan glfw)
