// Shared by the libFuzzer targets: bad input may only ever end in InputError (or the
// server's RequestError); anything else escaping a parser aborts, and libFuzzer reports
// it with the input that did it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#define BLENDMETRIC_FUZZ_TARGET(body)                                                 \
  extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) { \
    const std::string text(reinterpret_cast<const char*>(data), size);                \
    body;                                                                             \
    return 0;                                                                         \
  }
