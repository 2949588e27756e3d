#pragma once
// What jobs take on this machine, learnt from the renders done: milliseconds per megapixel
// (render, readback and encoding) for each style and size of model, a moving average. The
// render pool uses it not to start a job whose deadline leaves less time than that: the job
// would be cut off at its deadline having used a worker for nothing (goodput under overload).
// GL-free and thread-safe.
#include <cstddef>
#include <map>
#include <mutex>
#include <optional>
#include <string>

namespace atelier::engine {

class RenderCosts {
 public:
  // Records a finished job: `style` (a technique, or "sheet"), the model's triangles, the
  // pixels drawn (cells included) and the milliseconds it took. Jobs under kMinPixels are not
  // learnt from: their fixed costs would make big jobs look slower than they are.
  void record(const std::string& style, std::size_t triangles, double pixels, double ms);

  // The milliseconds such a job is expected to take, or nullopt when no job like it of at
  // least kMinPixels has finished yet, or when it is under kMinPixels itself (cheap: always
  // worth starting).
  std::optional<double> expectMs(const std::string& style, std::size_t triangles,
                                 double pixels) const;

  static constexpr double kMinPixels = 512.0 * 512.0;

 private:
  static std::string keyOf(const std::string& style, std::size_t triangles);
  mutable std::mutex mutex_;
  std::map<std::string, double> msPerMegapixel_;  // bounded: styles x 40 triangle classes
};

}  // namespace atelier::engine
