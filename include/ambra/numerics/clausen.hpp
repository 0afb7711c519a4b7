#pragma once

namespace ambra::numerics {

/// Clausen's integral Cl₂(θ) = -∫₀^θ log|2 sin(z/2)| dz = Σ_{n≥1} sin(nθ)/n²
/// (Prudnikov, Brychkov, Marichev vol. I, cited as [11] by paper 003 for Theorems 4 and 6).
/// Odd and 2π-periodic. Evaluated for θ reduced to [0, π] by the Bernoulli series
///   Cl₂(θ) = θ - θ log θ + Σ_{k≥1} 2 ζ(2k) θ^{2k+1} / (2k (2k+1) (2π)^{2k}),
/// which converges geometrically (ratio ≤ 1/4 on [0, π]); accurate to a few ulps of max(|Cl₂|, θ).
/// Cl₂(0) = Cl₂(π) = 0, Cl₂(π/2) = G (Catalan's constant 0.9159655941772190...), and the maximum
/// Cl₂(π/3) = 1.0149416064096536...
double clausen_cl2(double theta);

}  // namespace ambra::numerics
