# Chapter 07: the GPU raycaster.  GL entry points come from libOSMesa (GL_GLEXT_PROTOTYPES, no
# loader); GLFW loads Mesa's GLX driver for --window, which dispatches through the same libglapi.
# The GL pieces are a small library so that tests/gl can check them one by one.
add_library(ch07_gl STATIC gl_context.cpp gl_program.cpp ray_bounds_pass.cpp render_target.cpp volume_texture.cpp)
target_include_directories(ch07_gl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ch07_gl PUBLIC common PkgConfig::OSMESA)
target_compile_definitions(ch07_gl PUBLIC GL_GLEXT_PROTOTYPES
  PRIVATE VR_SHADER_DIR_DEFAULT="${CMAKE_SOURCE_DIR}/shaders")

add_executable(ch07_gpu_raycaster main.cpp window.cpp)
target_link_libraries(ch07_gpu_raycaster PRIVATE ch07_gl glfw)
# Where the default transfer function for phantoms lives (data/tf/phantom.tf), as in chapter 04.
target_compile_definitions(ch07_gpu_raycaster PRIVATE VR_TF_DIR="${CMAKE_SOURCE_DIR}/data/tf")
