#pragma once
// Who a request comes from: the TCP peer, or, when the peer is a proxy the operator trusts
// (--trusted-proxy), the client that proxy names in X-Forwarded-For or Forwarded (RFC 7239).
// Fairness, X-Atelier-Stream and the logs key clients by it: behind a balancer every client
// would otherwise be the balancer.
#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "atelier/http/message.hpp"

namespace atelier::http {

// A set of networks ("10.0.0.0/8", "fd00::/8", "127.0.0.1": a bare address is one host).
class TrustedProxies {
 public:
  TrustedProxies() = default;
  // Throws Error(kInvalidArgument, "trusted-proxy") naming the entry that is not an IPv4 or
  // IPv6 address with an optional prefix length in range.
  explicit TrustedProxies(const std::vector<std::string>& cidrs);

  bool empty() const { return networks_.empty(); }
  // Whether `address` (text, as the transport or a header gives it) lies in one of them. An
  // IPv4-mapped IPv6 address (::ffff:a.b.c.d) counts as its IPv4 address.
  bool contains(std::string_view address) const;

 private:
  struct Network {
    std::array<unsigned char, 16> bytes{};  // IPv4 as ::ffff:a.b.c.d
    int prefix = 128;                       // bits of `bytes` that must match
  };
  std::vector<Network> networks_;
};

// Which header the trusted proxies write. Only that one is read: a proxy that writes one
// passes the other through as the client sent it, so reading both would let a client name
// itself.
enum class ForwardedHeader { kXForwardedFor, kForwarded };

// The client's address: `peer` itself unless `peer` is trusted. From a trusted peer, the hops
// `header` lists (every such header, in order: X-Forwarded-For's addresses, with or without a
// port, or Forwarded's for= nodes) are walked from the nearest: trusted ones are skipped and
// the first other is the client. A hop that is not an address (a name, "unknown", garbage)
// ends the walk at the hop before it, which the trusted proxy vouched for. Every address
// returned is in canonical form, never a client's text.
std::string clientAddress(const std::string& peer, const Fields& headers,
                          const TrustedProxies& trusted,
                          ForwardedHeader header = ForwardedHeader::kXForwardedFor);

}  // namespace atelier::http
