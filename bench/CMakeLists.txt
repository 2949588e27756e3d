find_package(benchmark REQUIRED)
# In-process renderer benchmark: per style x size x model, draw / readback / encode separately.
add_executable(atelier_render_bench render_bench.cpp)
target_link_libraries(atelier_render_bench PRIVATE atelier_gl atelier_import atelier_media benchmark::benchmark)
target_compile_definitions(atelier_render_bench PRIVATE ATELIER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
