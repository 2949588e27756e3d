#pragma once
// One GL context and renderer shared by every GL test of the binary (creating a context costs
// ~25 ms and ~50 MB on llvmpipe), made on first use on the test thread.
#include <string>

#include "atelier/gl/renderer.hpp"

namespace atelier::test {

Renderer& sharedRenderer();
const GlInfo& sharedGlInfo();

// Renders samples/<model> with `job` (default job when omitted).
RenderResult renderSample(const std::string& model, const RenderJob& job);

}  // namespace atelier::test
