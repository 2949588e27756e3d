# RenderPool: GL worker threads, each owning its EGL context and Renderer, and encoder threads.
# Depends on the GL renderer; the API never does (it sees only atelier_service).
add_library(atelier_pool STATIC src/render_pool.cpp)
target_include_directories(atelier_pool PUBLIC include PRIVATE src)
target_link_libraries(atelier_pool PUBLIC atelier_service atelier_gl PRIVATE atelier_media)
