// The ANV1Simulation service's ground truth, from and to its wire shape.
#include "anv1/nao/simulation_service.hpp"

#include <string>
#include <vector>

#include "anv1/nao/errors.hpp"

namespace anv1::nao {

Value ground_truth_value(const GroundTruth& g) {
  std::vector<Value> f{Value::dynamic(Value(static_cast<int>(g.cell))), Value::dynamic(Value(g.u)),
                       Value::dynamic(Value(g.v)), Value::dynamic(Value(g.bearing))};
  return Value::list(Type::of(Type::Kind::Dynamic), std::move(f));
}

GroundTruth ground_truth_from_value(const Value& v) {
  const auto& f = v.items();
  const std::string what = std::string(kSimulationService) + "." + kGroundTruthMethod;
  if (f.size() != 4) throw ProtocolError(what + ": expected 4 fields, got " + std::to_string(f.size()));
  GroundTruth g;
  const std::int64_t cell = f[0].to_int();
  if (cell < 0 || cell >= kNumCells) throw ProtocolError(what + ": cell " + std::to_string(cell));
  g.cell = static_cast<Cell>(cell);
  g.u = f[1].to_double();
  g.v = f[2].to_double();
  g.bearing = f[3].to_double();
  return g;
}

}  // namespace anv1::nao
