#pragma once
// The range a known point's stated 1-sigma may take (survey file, plan file, simulator): a point
// known exactly does not exist, and a zero weight would make the adjustment singular.
namespace trenchtrace {

inline constexpr double kMinKnownPointSigma_m = 0.0005;
inline constexpr double kMaxKnownPointSigma_m = 100.0;
inline constexpr const char* kKnownPointSigmaRange = "must be a 1-sigma between 0.0005 and 100 m";

inline bool plausibleKnownPointSigma(double sigma_m) {
  return sigma_m >= kMinKnownPointSigma_m && sigma_m <= kMaxKnownPointSigma_m;
}

}  // namespace trenchtrace
