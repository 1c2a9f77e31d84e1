// From what the instructor sets (RVR, time or background, light step) to what a frame needs
// (sigma, B, E_t): the instrument model run backwards with the scene's own runway edge lights.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>

#include "caligo/core/fog_profile.hpp"
#include "caligo/core/illumination.hpp"
#include "caligo/core/instrument.hpp"
#include "caligo/core/scene.hpp"
#include "caligo/core/scheduler.hpp"

namespace caligo {

inline constexpr CandelaPerM2 kDefaultNightBackground{1e-3};

// A fog shape in ConditionInputs that is not one (names the field).
struct FogError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

struct ConditionInputs {
  Metres rvr = feet(1200.0);
  // The atmosphere given by its meteorological optical range instead (a host's "visibility"):
  // sigma = -ln(0.05) / MOR, and the RVR is what the instrument reads in it. Overrides `rvr`.
  std::optional<Metres> mor;
  std::optional<CandelaPerM2> background;  // overrides the sky's
  std::optional<UtcTime> time;             // the sky at the scene's reference point (or observer)
  std::optional<Observer> observer;
  SkyOptions sky{};
  CircuitSteps light_steps{};
  LightStepTable step_table{};
  InstrumentOptions instrument{};
  std::string runway;  // landing end for the instrument and the eye; empty: the scene's first
  std::optional<Candela> instrument_light;  // overrides the end's edge-light rating
  // Fog with height: the layer's shape (top, transition, σ of the air above; its fog_sigma is
  // ignored). The RVR (or MOR) then fixes σ at the instrument's height, and the layer's σ follows
  // (fog_for_instrument). None: one σ everywhere.
  std::optional<FogProfile> fog;
  Metres instrument_height{2.5};  // above the runway
};

struct Conditions {
  std::size_t runway_end = 0;  // index into scene.runway_ends
  CandelaPerM2 background{kDefaultNightBackground};
  std::optional<SkyState> sky;
  Candela instrument_intensity{0.0};  // at the step
  ExtinctionSetting extinction{};
  Metres rvr{0.0};  // what the instrument reads: the RVR set, or the one the MOR gives
  CircuitSteps light_steps{};
  double time_s = 0.0;  // frame clock: the Unix time of `time`, else 0
  // Fog with height, heights above `ground_up_m` (the landing end's elevation); none: the
  // extinction's σ everywhere.
  std::optional<FogProfile> fog;
  double ground_up_m = 0.0;

  // The horizontal illuminance on the ground: the sky's, or without a sky the overcast horizon's
  // that shows `background` (E = 7πB / 3).
  [[nodiscard]] Lux ambient_illuminance() const;
  // A frame at `eye` under these conditions.
  [[nodiscard]] FrameConditions frame(const EyePoint& eye, const LightStepTable& table = {}) const;
};

// std::invalid_argument for an unknown runway or an end without edge lights (and no override);
// std::domain_error when no atmosphere gives that RVR (FAA cut-off with weak lights), and when
// no fog layer of the shape given gives it (the air above denser than the instrument's σ), or
// FogError for a fog shape that is not one.
Conditions resolve_conditions(const Scene& scene, const ThresholdModel& threshold,
                              const ConditionInputs& in);

}  // namespace caligo
