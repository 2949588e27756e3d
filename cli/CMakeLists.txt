find_package(nlohmann_json 3.11 CONFIG REQUIRED)
add_executable(atelier main.cpp render_command.cpp info_command.cpp styles_command.cpp serve_command.cpp
                       huge_pages.cpp)
target_link_libraries(atelier PRIVATE atelier_server atelier_renderer CLI11::CLI11 nlohmann_json::nlohmann_json)
