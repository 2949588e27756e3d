#pragma once
// A render or sheet request (GET query or POST JSON) to the job it asks for, and the server's
// limits on it. No I/O: everything here is a pure function of the request.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "atelier/api/server_options.hpp"
#include "atelier/core/render_job.hpp"
#include "atelier/http/message.hpp"
#include "atelier/media/image_format.hpp"

namespace atelier::server {

struct RenderRequest {
  RenderJob job;
  std::vector<std::string> sheetStyles;  // sheets only: the styles, in order
  int sheetColumns = 0;                  // sheets only: 0 = automatic
  bool sheet = false;
  // The image format and quality: `format` / `quality` (else PNG; the handler may negotiate
  // by Accept when formatNamed is false). The matte is the job's background.
  EncodeOptions encoding;
  bool formatNamed = false;
  unsigned pass = 0;  // pass=: the answer is this pass (a PNG, render_passes.hpp), not the beauty
  nlohmann::json canonical;  // canonicalJob(job): its style resolved, every parameter checked
};

// The job document of a GET query (numbers parsed here so errors name the field). Throws
// Error(kInvalidArgument, field) for an unknown parameter, a malformed number or boolean.
nlohmann::json jobDocumentFromQuery(const http::Fields& query, bool sheet);

// The names jobDocumentFromQuery accepts ("p.NAME" stands for every style parameter), in
// the order docs/openapi.json lists them.
std::vector<std::string> renderQueryParameters(bool sheet);

// The request's job: the query for GET, the JSON body for POST. Throws HttpError(400,
// "invalid_json") for a body that is not JSON, and Error (kInvalidArgument / kNotFound, with
// the field) for a job that is invalid, names an unknown style or has an invalid parameter.
RenderRequest parseRenderRequest(const http::Request& request, bool sheet);

// A turntable: the still's request (its azimuth is the first frame's) and the turn.
struct TurntableRequest {
  RenderRequest still;
  int frames = 24;
  double fps = 12;
  int quality = -1;  // animated WebP: -1 lossless, 0-100 lossy
};

// GET query or POST body of /api/v1/turntable: the render fields plus "frames" (2-360),
// "fps" (0-60] and "format" ("webp", the only one the server writes). The camera is fitted on
// the bounding sphere unless the request says otherwise. Throws like parseRenderRequest.
TurntableRequest parseTurntableRequest(const http::Request& request);

// The server's limits (--max-side, --max-pixels counting every sheet cell, --max-samples).
// Throws Error(kLimitExceeded / kInvalidArgument) naming the field.
void checkServerLimits(const RenderRequest& request, const ServerOptions& options);
// A turntable's too: the still's, and frames x width x height within --max-turntable-pixels.
void checkServerLimits(const TurntableRequest& request, const ServerOptions& options);

// "1"/"true"/"yes"/"on" and "0"/"false"/"no"/"off" (as style parameters accept them); throws
// Error(kInvalidArgument, field) for anything else.
bool parseBoolean(const std::string& field, const std::string& text);

}  // namespace atelier::server
