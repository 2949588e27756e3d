# The HTTP side, GL-free: it renders through engine's RenderService interface and never links
# the GL renderer (atelier serve hands it engine's RenderPool).
#   http/ atelier_http  HTTP/1.1 transport and request parsing over Boost.Beast (fuzzed alone)
#   api/  atelier_api   routes, job parsing, caches, models and uploads, metrics
find_package(Boost 1.81 REQUIRED)
find_package(Threads REQUIRED)
add_subdirectory(http)
add_subdirectory(api)
