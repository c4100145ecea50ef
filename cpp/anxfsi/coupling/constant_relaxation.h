// Fixed relaxation x^(k+1) = x^k + omega r^k: the reference the other
// accelerators are measured against.
#pragma once

#include "anxfsi/coupling/interface_accelerator.h"

namespace anxfsi::coupling
{
/// Constant under-relaxation. Converges for a linear map with eigenvalues
/// lambda iff all |1 - omega (1 - lambda)| < 1, so strong added mass needs
/// a small omega and many iterations.
class ConstantRelaxation : public InterfaceAccelerator
{
public:
  /// @param[in] omega relaxation factor (1: plain fixed-point iteration)
  explicit ConstantRelaxation(double omega);

  std::string name() const override { return "constant"; }
  void start_step() override { _iteration = 0; }
  std::vector<double> next(std::span<const double> x,
                           std::span<const double> r) override;
  AcceleratorInfo info() const override { return {_omega, -1}; }
  AcceleratorState state() const override;
  void restore(const AcceleratorState& state) override;

private:
  double _omega;
  int _iteration = 0;
};
} // namespace anxfsi::coupling
