// The approach categories' minimum RVRs and the standard lightings' horizon backgrounds: the
// facts `caligo rvr table`, `caligo demo` and the reports share, in one place.
#pragma once

#include <array>

#include "caligo/core/conditions.hpp"
#include "caligo/core/units.hpp"

namespace caligo {

struct ApproachCategory {
  const char* name;
  double minimum_rvr_ft;
};
// Minimum RVR by approach category, as the RVR paper's table of categories gives them (the US
// minima of FAA Order 8400.13 / AC 120-28 for CAT I to IIIb).
inline constexpr std::array<ApproachCategory, 5> kApproachCategories{{{"nonprecision", 2400},
                                                                      {"CAT I", 1800},
                                                                      {"CAT II", 1200},
                                                                      {"CAT IIIa", 700},
                                                                      {"CAT IIIb", 150}}};

struct StandardLighting {
  const char* name;
  CandelaPerM2 background;  // the horizon's luminance
};
// Day: an overcast horizon of 1000 cd/m² (the CIE overcast sky's horizon under about 7 klx,
// B = 3E/7π; a day of fog is overcast); twilight 10 cd/m²; night: a dark horizon
// (kDefaultNightBackground).
inline constexpr StandardLighting kDay{"day", CandelaPerM2(1000.0)};
inline constexpr StandardLighting kTwilight{"twilight", CandelaPerM2(10.0)};
inline constexpr StandardLighting kNight{"night", kDefaultNightBackground};
inline constexpr std::array<StandardLighting, 3> kStandardLightings{kDay, kTwilight, kNight};

}  // namespace caligo
