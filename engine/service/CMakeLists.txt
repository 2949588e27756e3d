# The render service as the API sees it (a bounded queue of tasks answered by callback), and the
# GL-free policy behind RenderPool: the frame-memory budget and what jobs cost here.
add_library(atelier_service STATIC
  src/memory_budget.cpp
  src/render_costs.cpp
  src/render_queue.cpp
  src/frame_reservation.cpp
  src/scene_residency.cpp)
target_include_directories(atelier_service PUBLIC include PRIVATE src)
target_link_libraries(atelier_service PUBLIC atelier_core atelier_media Threads::Threads)
