// Student's t distribution's two-sided tail, for tests of a difference of means whose variance
// is itself estimated (io/statistical_compare.h), and the regularized incomplete beta function
// it is made of. Written here rather than taken from a library: it is the only special function
// terrell needs, and Boost.Math or GSL would be a dependency for one call.
#pragma once

namespace terrell {

// I_x(a, b) = B(x; a, b) / B(a, b), for a, b > 0 and 0 <= x <= 1 (std::invalid_argument
// otherwise): the continued fraction of Numerical Recipes' betacf (3rd ed., 6.4), evaluated by
// the modified Lentz method, on the side of x where it converges fast (x < (a + 1)/(a + b + 2),
// else through I_x(a, b) = 1 - I_{1-x}(b, a)). Relative accuracy 1e-12 for a, b up to 10^3,
// falling to 1e-7 at 10^8 (the prefactor's lgamma terms cancel; measured against mpmath).
double regularizedIncompleteBeta(double a, double b, double x);

// P(|T| >= |t|) for T of Student's t distribution with dof > 0 degrees of freedom (not
// necessarily an integer: Welch-Satterthwaite's are not): I_{dof/(dof + t²)}(dof/2, 1/2).
// dof >= kNormalDof (+inf included) is the normal distribution's erfc(|t|/sqrt 2): there the two
// differ by about (t⁴ + 2t² − 1)/(4 dof) relative, under 1e-5 for |t| < 6. A NaN t gives NaN;
// dof <= 0 or NaN is std::invalid_argument.
double studentTwoSidedP(double t, double dof);
constexpr double kNormalDof = 1e8;

}  // namespace terrell
