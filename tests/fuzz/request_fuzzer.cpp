// The experiment server's JSON request bodies.
#include "blendmetric/server/request_parser.h"
#include "fuzz_target.h"

BLENDMETRIC_FUZZ_TARGET({
  using namespace blendmetric::server;
  try {
    parse_session_request(text);
  } catch (const RequestError&) {
  }
  try {
    parse_answer_request(text);
  } catch (const RequestError&) {
  }
  try {
    parse_complete_request(text);
  } catch (const RequestError&) {
  }
})
