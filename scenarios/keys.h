// the vocabulary of a scenario's description (describe.h): a key with its
// unit, range and doc line, and the names of every enumerated setting.
#pragma once

#include <array>
#include <string_view>

#include "scenarios/scenario.h"

namespace cablesim::scenario {

// the range of a number (of every component of a vector): [lo, hi], or
// open at an end that the flag says so of, as the libraries that take the
// value require ((0, 1e6] for a gain that must be positive)
struct Range {
  double lo = 0, hi = 0;
  bool lo_open = false, hi_open = false;
};

// one key of a section: name, unit ("" for none), range and the line of the
// docs' key table; default_text replaces the printed default where the
// default is computed from other keys ("solid body of the shape")
struct Key {
  const char* name;
  const char* unit;
  Range range;
  const char* doc;
  const char* default_text = nullptr;
};

// a key that only some settings of its section take (cable.stiffness only
// for elastic and rope cables): given elsewhere it is an error saying why,
// and the written scenario leaves it out
struct Applies {
  bool yes = true;
  const char* why = "";
};

// the YAML words of an enumeration, in the enumeration's order
template <class E, size_t N>
struct Names {
  std::array<const char*, N> words;
  const char* operator()(E e) const { return words[static_cast<size_t>(e)]; }
  // false if w is not one of the words
  bool parse(std::string_view w, E& e) const {
    for (size_t i = 0; i < N; ++i) {
      if (w == words[i]) {
        e = static_cast<E>(i);
        return true;
      }
    }
    return false;
  }
};

inline constexpr Names<Integrator, 3> kIntegrators{{"Euler", "RK4", "implicit"}};
inline constexpr Names<LoadShape, 3> kLoadShapes{{"box", "cylinder", "sphere"}};
inline constexpr Names<CableModel, 3> kCableModels{{"rigid", "elastic", "rope"}};
inline constexpr Names<ControllerKind, 4> kControllers{{"nmpc", "hover", "geometric", "python"}};
inline constexpr Names<CommandKind, 2> kCommandKinds{{"position", "attitude"}};
inline constexpr Names<SolverMode, 3> kSolverModes{{"rti", "rti_qp", "sqp"}};
inline constexpr Names<ReferenceInput, 2> kReferenceInputs{{"node", "interval"}};
inline constexpr Names<TimingMode, 3> kTimingModes{{"ideal", "measured", "modelled"}};
inline constexpr Names<InnerLoopMode, 2> kInnerLoopModes{{"position", "attitude"}};
inline constexpr Names<CameraMode, 4> kCameraModes{{"follow", "fixed", "top", "side"}};
inline constexpr Names<Interpolation, 4> kInterpolations{{"min_jerk", "hermite", "spline", "min_snap"}};
inline constexpr Names<ShapeKind, 3> kShapeKinds{{"none", "circle", "figure_eight"}};

}  // namespace cablesim::scenario
