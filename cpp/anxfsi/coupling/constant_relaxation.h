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

  CouplingMethod method() const override { return CouplingMethod::constant; }
  void start_step() override { _state.iteration = 0; }
  std::vector<double> next(std::span<const double> x,
                           std::span<const double> r) override;
  AcceleratorInfo info() const override { return {_state.omega, -1, {}}; }
  void commit() override { _committed = _state; }
  void write_checkpoint(checkpoint::Writer& out, const std::string& prefix,
                        std::span<const std::int64_t> nodes) const override;
  void read_checkpoint(const checkpoint::Reader& in, const std::string& prefix,
                       std::span<const std::int64_t> nodes) override;

private:
  struct State
  {
    int iteration = 0; ///< next() calls in the current step
    double omega = 0;  ///< the relaxation factor
  };
  State _state, _committed;
};
} // namespace anxfsi::coupling
