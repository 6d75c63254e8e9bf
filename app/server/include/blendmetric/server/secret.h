// The server's secrets: the random ids and tokens of assignments and the researcher, and
// their comparison in constant time (a token is not guessed one character at a time).
#pragma once

#include <string>

namespace blendmetric::server {

// `bytes` random bytes from std::random_device as 2 * bytes lowercase hex digits.
// Thread-safe.
std::string random_hex(int bytes);

// Whether a == b, in time that depends on their lengths only.
bool same_secret(const std::string& a, const std::string& b);

}  // namespace blendmetric::server
