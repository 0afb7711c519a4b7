#pragma once

#include <string>
#include <vector>

#include "ambra/lti/state_space.hpp"

namespace ambra::lti {

/// Sign of the feedback path. Negative feedback means u1 = r - y2 (the convention of both papers:
/// the loop L closes as (I + L)^-1); positive feedback means u1 = r + y2.
enum class FeedbackSign { kNegative, kPositive };

/// Series connection: y = G2 G1 u (G1 first). Requires G1.outputs == G2.inputs in number; the
/// result takes G1's input names and G2's output names. States: [x1; x2].
StateSpace series(const StateSpace& g1, const StateSpace& g2);

/// Parallel connection: y = (G1 + G2) u. Both must have the same input and output counts; names
/// are taken from G1. States: [x1; x2].
StateSpace parallel(const StateSpace& g1, const StateSpace& g2);

/// Feedback of G1 (forward path) with G2 (feedback path): u1 = r ∓ y2, u2 = y1, output y1.
///   negative: y = (I + G1 G2)^-1 G1 r
/// Throws std::invalid_argument when I ± D1 D2 is singular (the loop is not well posed) or the
/// dimensions do not fit. Inputs named as G1's inputs, outputs as G1's outputs. States: [x1; x2].
StateSpace feedback(const StateSpace& g1, const StateSpace& g2,
                    FeedbackSign sign = FeedbackSign::kNegative);

/// Block-diagonal append: inputs [u1; u2], outputs [y1; y2], states [x1; x2].
StateSpace append(const StateSpace& g1, const StateSpace& g2);
/// Append of any number of systems (at least one).
StateSpace append(const std::vector<StateSpace>& systems);

/// Keep the listed inputs and outputs (by index, in the order given). Throws on a bad index.
StateSpace select(const StateSpace& g, const std::vector<int>& inputs,
                  const std::vector<int>& outputs);
/// Keep the listed inputs and outputs by name. Throws std::invalid_argument naming an unknown one.
StateSpace select(const StateSpace& g, const std::vector<std::string>& inputs,
                  const std::vector<std::string>& outputs);

/// The same system with new signal names (empty list: keep the old names).
StateSpace rename(const StateSpace& g, std::vector<std::string> input_names,
                  std::vector<std::string> output_names);

}  // namespace ambra::lti
