#include "atelier/http/client_address.hpp"

#include <algorithm>
#include <boost/asio/ip/address.hpp>
#include <charconv>
#include <optional>

#include "atelier/core/error.hpp"
#include "field_text.hpp"

namespace atelier::http {

namespace {

namespace ip = boost::asio::ip;

// An address as 16 bytes, IPv4 mapped into IPv6 (so one network list serves both).
std::optional<std::array<unsigned char, 16>> bytesOf(std::string_view text) {
  boost::system::error_code ec;
  const ip::address a = ip::make_address(std::string(text), ec);
  if (ec) return std::nullopt;
  if (a.is_v4()) return ip::make_address_v6(ip::v4_mapped, a.to_v4()).to_bytes();
  return a.to_v6().to_bytes();
}

// Canonical text of an address: IPv4 (mapped ones too) dotted, IPv6 compressed.
std::optional<std::string> canonical(std::string_view text) {
  const auto bytes = bytesOf(text);
  if (!bytes) return std::nullopt;
  const ip::address_v6 v6(*bytes);
  if (v6.is_v4_mapped()) return ip::make_address_v4(ip::v4_mapped, v6).to_string();
  return v6.to_string();
}

// Forwarded's node: "192.0.2.1", "192.0.2.1:80", "[2001:db8::1]", "[2001:db8::1]:80" (RFC
// 7239 section 6), quotes already removed; X-Forwarded-For's is a bare address.
std::string_view nodeAddress(std::string_view node) {
  if (!node.empty() && node.front() == '[') {
    const auto close = node.find(']');
    return close == std::string_view::npos ? std::string_view() : node.substr(1, close - 1);
  }
  const auto colon = node.find(':');
  if (colon != std::string_view::npos && node.find(':', colon + 1) == std::string_view::npos)
    return node.substr(0, colon);  // IPv4 with a port (two colons or more: bare IPv6)
  return node;
}

// The hops `header` lists, farthest first (every such header, in order).
std::vector<std::string_view> hops(const Fields& headers, ForwardedHeader header) {
  std::vector<std::string_view> out;
  const auto split = [&](std::string_view list, auto&& take) {
    for (std::size_t start = 0; start <= list.size();) {
      const std::size_t comma = std::min(list.find(',', start), list.size());
      take(trimOws(list.substr(start, comma - start)));
      start = comma + 1;
    }
  };
  if (header == ForwardedHeader::kXForwardedFor) {
    // Hops as addresses, or with a port as some proxies write them ("192.0.2.1:4711").
    for (const auto& [name, value] : headers)
      if (name == "x-forwarded-for")
        split(value, [&](std::string_view hop) { out.push_back(nodeAddress(hop)); });
    return out;
  }
  for (const auto& [name, value] : headers) {
    if (name != "forwarded") continue;
    split(value, [&](std::string_view element) {
      std::string_view node;  // an element without for= is a hop we cannot name
      for (std::size_t start = 0; start <= element.size();) {
        const std::size_t semi = std::min(element.find(';', start), element.size());
        const std::string_view pair = trimOws(element.substr(start, semi - start));
        if (pair.size() > 4 && (pair[0] | 0x20) == 'f' && (pair[1] | 0x20) == 'o' &&
            (pair[2] | 0x20) == 'r' && pair[3] == '=') {
          node = pair.substr(4);
          if (node.size() >= 2 && node.front() == '"' && node.back() == '"')
            node = node.substr(1, node.size() - 2);
        }
        start = semi + 1;
      }
      out.push_back(nodeAddress(node));
    });
  }
  return out;
}

}  // namespace

TrustedProxies::TrustedProxies(const std::vector<std::string>& cidrs) {
  for (const std::string& entry : cidrs) {
    const auto fail = [&]() {
      throw Error(ErrorCode::kInvalidArgument,
                  "--trusted-proxy '" + entry +
                      "' is not an address or network (e.g. 10.0.0.0/8, fd00::/8, 127.0.0.1)",
                  "trusted-proxy");
    };
    const std::string_view text = trimOws(entry);  // "10.0.0.0/8, fd00::/8" from the environment
    const auto slash = text.find('/');
    const auto bytes = bytesOf(text.substr(0, slash));
    if (!bytes) fail();
    const bool v4 = text.substr(0, slash).find(':') == std::string_view::npos;

    Network n{*bytes, 128};
    if (slash != std::string_view::npos) {
      int bits = -1;
      const std::string_view digits = text.substr(slash + 1);
      const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), bits);
      if (ec != std::errc() || end != digits.data() + digits.size() || bits < 0 ||
          bits > (v4 ? 32 : 128))
        fail();
      n.prefix = v4 ? 96 + bits : bits;
      // An IPv4-mapped network shorter than the mapping itself (::ffff:10.0.0.0/8) would
      // trust every IPv4 peer: refused; the IPv4 form says what is meant.
      if (!v4 && ip::address_v6(*bytes).is_v4_mapped() && bits < 96) fail();
    }
    networks_.push_back(n);
  }
}

bool TrustedProxies::contains(std::string_view address) const {
  const auto bytes = bytesOf(address);
  if (!bytes) return false;
  for (const Network& n : networks_) {
    bool match = true;
    for (int bit = 0; bit < n.prefix && match; bit += 8) {
      const int take = std::min(8, n.prefix - bit);
      const auto mask = static_cast<unsigned char>(0xFF << (8 - take));
      const auto i = static_cast<std::size_t>(bit / 8);
      match = ((*bytes)[i] & mask) == (n.bytes[i] & mask);
    }
    if (match) return true;
  }
  return false;
}

std::string clientAddress(const std::string& peer, const Fields& headers,
                          const TrustedProxies& trusted, ForwardedHeader header) {
  std::string client = canonical(peer).value_or(peer);  // the nearest hop vouched for so far
  if (trusted.empty() || !trusted.contains(peer)) return client;
  std::vector<std::string_view> list = hops(headers, header);
  std::reverse(list.begin(), list.end());  // the nearest first
  for (const std::string_view hop : list) {
    const auto address = canonical(hop);
    if (!address) break;  // not an address: trust ends at the hop before it
    client = *address;
    if (!trusted.contains(*address)) break;
  }
  return client;
}

}  // namespace atelier::http
