# What renders and imports, for `atelier serve` and the CLI's batch alike:
#   service/   atelier_service    (GL-free) the RenderService interface the API renders through,
#                                 the frame-memory budget, measured render costs, queue policy
#   importers/ atelier_importers  (GL-free) imports in sandboxed worker processes (rlimits,
#                                 Landlock, seccomp) and the worker itself
#   pool/      atelier_pool       (GL) RenderPool: GL worker threads, each owning its context
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SECCOMP REQUIRED IMPORTED_TARGET libseccomp)
add_subdirectory(service)
add_subdirectory(importers)
add_subdirectory(pool)
