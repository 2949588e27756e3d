# HTTP/1.1 transport and request parsing over Boost.Beast: no GL, no renderer, no models.
add_library(atelier_http STATIC
  src/utf8.cpp
  src/message.cpp
  src/target.cpp
  src/multipart.cpp
  src/negotiation.cpp
  src/router.cpp
  src/error_response.cpp
  src/beast_request.cpp
  src/exchange.cpp
  src/http_server.cpp
  src/request_id.cpp
  src/client_address.cpp)
target_include_directories(atelier_http PUBLIC include PRIVATE src)
target_link_libraries(atelier_http PUBLIC Boost::headers Threads::Threads nlohmann_json::nlohmann_json PRIVATE atelier_core)
target_compile_definitions(atelier_http PUBLIC BOOST_ASIO_NO_DEPRECATED)
