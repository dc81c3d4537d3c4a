// Scenario loader: every kind of bad input is rejected with one exact, one-line message
// "source:line:column: key.path: what is wrong (expected ..., got ...)".
#include <limits>
#include <ostream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "quadmpc/scenario/loader.hpp"

namespace quadmpc {
namespace {

struct BadInput {
  const char* name;  ///< test name
  std::string yaml;
  std::vector<std::string> overrides;
  std::string message;  ///< exact what()
};

// gtest names the failing case instead of dumping its bytes.
void PrintTo(const BadInput& bad, std::ostream* os) { *os << bad.name; }

std::string error_of(const std::string& yaml, const std::vector<std::string>& overrides) {
  try {
    load_scenario_string(yaml, "bad.yaml", overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

const std::string kPoles13 = "[-0.1, -0.1, -0.1, -0.03, -0.03, -0.03, 0.3, 0.3, 0.6, 0.6, -0.05, -0.05, -0.05]";

std::string nested_blocks(int depth) {
  std::string s = "obstacles:\n";
  for (int i = 0; i < depth; ++i) s += std::string(2 * i + 2, ' ') + "-\n";
  return s;
}

// clang-format off
const std::vector<BadInput> kBadInputs = {
  // Structure and keys.
  {"UnknownKeySuggestion", "controller:\n  stage1:\n    horizn: 5\n", {},
   "bad.yaml:3:5: controller.stage1.horizn: unknown key (expected one of horizon; did you mean 'horizon'?)"},
  {"UnknownTopLevelKey", "Vehicle: {}\n", {},
   "bad.yaml:1:1: Vehicle: unknown key (expected one of name, seed, duration, gravity, vehicle, start, goal, "
   "obstacles, wind, noise, plant, controller, observer, forest; did you mean 'vehicle'?)"},
  {"UnknownObstacleKey", "obstacles:\n  - {centre: [5, 5], radius: 1}\n", {},
   "bad.yaml:2:6: obstacles.0.centre: unknown key (expected one of center, radius, velocity; did you mean 'center'?)"},
  {"MissingObstacleKey", "obstacles:\n  - {center: [5, 5]}\n", {},
   "bad.yaml:2:5: obstacles.0.radius: missing key (expected keys center, radius, velocity (optional), got no 'radius')"},
  {"DuplicateKey", "vehicle:\n  mass: 1\n  mass: 2\n", {},
   "bad.yaml:3:3: vehicle.mass: duplicate key (expected each key once, got a second 'mass'; the first is at "
   "line 2, column 3)"},
  {"DuplicateTopLevelKey", "{seed: 1, seed: 1}", {},
   "bad.yaml:1:11: seed: duplicate key (expected each key once, got a second 'seed'; the first is at line 1, "
   "column 2)"},
  {"NonStringKey", "? [a]\n: 1\n", {},
   "bad.yaml:1:3: key is not a string (expected a key name, got a list of 1)"},
  {"TopLevelList", "- 1\n- 2\n", {},
   "bad.yaml:1:1: top level is not a map (expected a mapping of keys, got a list of 2)"},
  {"TopLevelScalar", "just text\n", {},
   "bad.yaml:1:1: top level is not a map (expected a mapping of keys, got 'just text')"},
  // Types.
  {"StringForNumber", "vehicle:\n  mass: heavy\n", {},
   "bad.yaml:2:9: vehicle.mass: wrong type (expected a number, got 'heavy')"},
  {"QuotedNumber", "vehicle:\n  mass: \"1.5\"\n", {},
   "bad.yaml:2:9: vehicle.mass: wrong type (expected a number, got the string \"1.5\")"},
  {"NullForNumber", "vehicle:\n  mass:\n", {},
   "bad.yaml:2:3: vehicle.mass: wrong type (expected a number, got null)"},
  {"MapForList", "goal:\n  position: {x: 1}\n", {},
   "bad.yaml:2:13: goal.position: wrong type (expected a list of 3 numbers, got a map)"},
  {"ListForMap", "vehicle: [1]\n", {},
   "bad.yaml:1:10: vehicle: wrong type (expected a map, got a list of 1)"},
  {"WrongListLength", "goal:\n  position: [1, 2]\n", {},
   "bad.yaml:2:13: goal.position: wrong length (expected a list of 3 numbers, got a list of 2)"},
  {"HexNumber", "duration: 0x10\n", {},
   "bad.yaml:1:11: duration: wrong type (expected a number, got '0x10')"},
  {"FractionalInteger", "controller:\n  stage1:\n    horizon: 1.5\n", {},
   "bad.yaml:3:14: controller.stage1.horizon: wrong type (expected an integer, got '1.5')"},
  {"UnknownEnumValue", "controller:\n  solver: fast\n", {},
   "bad.yaml:2:11: controller.solver: unknown value (expected ipopt or riccati, got 'fast')"},
  {"ExplicitTag", "duration: !!str 5\n", {},
   "bad.yaml:1:11: duration: explicit tags are not supported (expected an untagged value, got tag "
   "'tag:yaml.org,2002:str')"},
  // Numbers.
  {"NaN", "duration: .nan\n", {},
   "bad.yaml:1:11: duration: non-finite number (expected a finite number, got '.nan')"},
  {"Infinity", "gravity: -.inf\n", {},
   "bad.yaml:1:10: gravity: non-finite number (expected a finite number, got '-.inf')"},
  {"Overflow", "duration: 1e999\n", {},
   "bad.yaml:1:11: duration: non-finite number (expected a finite number, got '1e999')"},
  {"Underflow", "duration: 1e-999\n", {},
   "bad.yaml:1:11: duration: number underflows (expected 0 or a magnitude of at least 4.9406564584124654e-324, "
   "got '1e-999')"},
  {"HugeSeedFloat", "seed: 1e30\n", {},
   "bad.yaml:1:7: seed: wrong type (expected a non-negative integer, got '1e30')"},
  {"HugeSeedInteger", "seed: 100000000000000000000000\n", {},
   "bad.yaml:1:7: seed: integer out of range (expected at most 18446744073709551615 in magnitude, got "
   "'100000000000000000000000')"},
  {"NegativeSeed", "seed: -1\n", {},
   "bad.yaml:1:7: seed: out of range (expected a non-negative integer, got '-1')"},
  {"HugeHorizon", "controller:\n  stage1:\n    horizon: 99999999999\n", {},
   "bad.yaml:3:14: controller.stage1.horizon: integer out of range (expected at most 2147483647 in magnitude, "
   "got '99999999999')"},
  // Semantic checks.
  {"NegativeMass", "vehicle:\n  mass: -0.468\n", {},
   "bad.yaml:2:9: vehicle.mass: out of range (expected > 0 kg, got -0.468)"},
  {"ZeroInertia", "vehicle:\n  inertia: [1e-3, 0, 1e-3]\n", {},
   "bad.yaml:2:19: vehicle.inertia.1: out of range (expected > 0 kg m^2, got 0)"},
  {"NegativeVehicleRadius", "vehicle:\n  radius: -1\n", {},
   "bad.yaml:2:11: vehicle.radius: out of range (expected >= 0 m, got -1)"},
  {"NegativeObstacleRadius", "obstacles:\n  - {center: [5, 5], radius: -0.5}\n", {},
   "bad.yaml:2:30: obstacles.0.radius: out of range (expected > 0 m, got -0.5)"},
  {"TooManyObstacles",
   "obstacles: [" + [] { std::string s; for (int i = 0; i < 41; ++i) s += "{center: [" + std::to_string(i) + ", 20], radius: 0.3}, "; return s; }() + "]\n", {},
   "bad.yaml:1:12: obstacles: too many obstacles (expected at most 40, got 41)"},
  {"EmptyHorizon", "controller:\n  stage1:\n    horizon: 0\n", {},
   "bad.yaml:3:14: controller.stage1.horizon: empty horizon (expected 1 to 200 steps, got 0)"},
  {"NegativeHorizon", "controller:\n  stage2:\n    horizon: -3\n", {},
   "bad.yaml:3:14: controller.stage2.horizon: empty horizon (expected 1 to 200 steps, got -3)"},
  {"LongHorizon", "controller:\n  stage2:\n    horizon: 201\n", {},
   "bad.yaml:3:14: controller.stage2.horizon: out of range (expected 1 to 200 steps, got 201)"},
  {"PeriodTooLong", "controller:\n  dt: 2\n", {},
   "bad.yaml:2:7: controller.dt: out of range (expected a value in (0, 1] s, got 2)"},
  {"TiltTooLarge", "controller:\n  random_tilt: 0.6\n", {},
   "bad.yaml:2:16: controller.random_tilt: out of range (expected a value in [0, 0.5] rad, got 0.6)"},
  {"NoSubsteps", "plant:\n  substeps: 0\n", {},
   "bad.yaml:2:13: plant.substeps: out of range (expected 1 to 1000, got 0)"},
  {"ZeroIterations", "controller:\n  max_iterations: 0\n", {},
   "bad.yaml:2:19: controller.max_iterations: out of range (expected 1 to 10000, got 0)"},
  {"ZeroInputWeight", "controller:\n  weights: {input: 0}\n", {},
   "bad.yaml:2:20: controller.weights.input: out of range (expected > 0 1/N^2, got 0)"},
  {"EmptyName", "name: \"\"\n", {},
   "bad.yaml:1:7: name: empty name (expected a non-empty string, got \"\")"},
  {"MultiLineName", "name: \"a\\nb\"\n", {},
   "bad.yaml:1:7: name: control character in name (expected a one-line printable name, got \"a\\nb\")"},
  {"StartInsideObstacle", "start:\n  position: [2, 0, 1]\nobstacles:\n  - {center: [2.3, 0.1], radius: 0.5}\n", {},
   "bad.yaml:2:13: start.position: inside inflated obstacle 0 (expected an x-y distance from (2.3, 0.1) of at "
   "least 0.9 m = radius + vehicle.radius + controller.obstacle_margin, got 0.3162 m)"},
  {"ObstacleOnDefaultStart", "obstacles:\n  - {center: [0.5, 0.1], radius: 0.5}\n", {},
   "bad.yaml:2:5: obstacles.0: inflated obstacle contains the start position (expected an x-y distance from "
   "start.position (0, 0) of at least 0.9 m = radius + vehicle.radius + controller.obstacle_margin, got 0.5099 m)"},
  {"GoalInsideObstacle", "goal:\n  position: [5, 5, 1]\nobstacles:\n  - {center: [5.5, 5], radius: 0.3}\n", {},
   "bad.yaml:2:13: goal.position: inside inflated obstacle 0 (expected an x-y distance from (5.5, 5) of at "
   "least 0.7 m = radius + vehicle.radius + controller.obstacle_margin, got 0.5 m)"},
  {"InflationByVehicleRadius", "vehicle: {radius: 3}\nobstacles:\n  - {center: [2, 1], radius: 0.5}\n", {},
   "bad.yaml:3:5: obstacles.0: inflated obstacle contains the start position (expected an x-y distance from "
   "start.position (0, 0) of at least 3.6 m = radius + vehicle.radius + controller.obstacle_margin, got 2.236 m)"},
  // Dryden turbulence (wind.dryden.*).
  {"DrydenNegativeIntensity", "wind:\n  model: dryden\n  dryden:\n    intensity: [0.5, -0.1, 0.2]\n", {},
   "bad.yaml:4:22: wind.dryden.intensity.1: out of range (expected >= 0 m/s, got -0.1)"},
  {"DrydenIntensityTooShort", "wind:\n  dryden:\n    intensity: [0.5, 0.2]\n", {},
   "bad.yaml:3:16: wind.dryden.intensity: wrong length (expected a list of 3 numbers, got a list of 2)"},
  {"DrydenZeroLengthScale", "wind:\n  dryden:\n    length_scale: [23, 23, 0]\n", {},
   "bad.yaml:3:28: wind.dryden.length_scale.2: out of range (expected > 0 m, got 0)"},
  {"DrydenInfiniteLengthScale", "wind:\n  dryden:\n    length_scale: [.inf, 23, 3]\n", {},
   "bad.yaml:3:20: wind.dryden.length_scale.0: non-finite number (expected a finite number, got '.inf')"},
  {"DrydenZeroAirspeed", "wind:\n  dryden:\n    airspeed: 0\n", {},
   "bad.yaml:3:15: wind.dryden.airspeed: out of range (expected > 0 m/s, got 0)"},
  {"DrydenNanAirspeed", "wind:\n  dryden:\n    airspeed: .nan\n", {},
   "bad.yaml:3:15: wind.dryden.airspeed: non-finite number (expected a finite number, got '.nan')"},
  {"DrydenNegativeDrag", "wind:\n  dryden: {drag_coefficient: -0.5}\n", {},
   "bad.yaml:2:30: wind.dryden.drag_coefficient: out of range (expected >= 0 1/s, got -0.5)"},
  {"DrydenTextDrag", "wind:\n  dryden: {drag_coefficient: strong}\n", {},
   "bad.yaml:2:30: wind.dryden.drag_coefficient: wrong type (expected a number, got 'strong')"},
  {"DrydenOverrideAirspeed", "{}", {"wind.model=dryden", "wind.dryden.airspeed=-2"},
   "--set:2:22: wind.dryden.airspeed: out of range (expected > 0 m/s, got -2)"},
  {"DrydenUnknownKey", "wind:\n  dryden:\n    sigma: 1\n", {},
   "bad.yaml:3:5: wind.dryden.sigma: unknown key (expected one of intensity, length_scale, airspeed, "
   "drag_coefficient; did you mean 'airspeed'?)"},
  {"DrydenMisspelledModel", "wind:\n  model: dryde\n", {},
   "bad.yaml:2:10: wind.model: unknown value (expected constant, gusts or dryden, got 'dryde')"},
  // controller.model and goal.yaw.
  {"UnknownControllerModel", "controller:\n  model: fullish\n", {},
   "bad.yaml:2:10: controller.model: unknown value (expected paper or full, got 'fullish')"},
  {"OverrideUnknownControllerModel", "{}", {"controller.model=ful"},
   "--set:1:18: controller.model: unknown value (expected paper or full, got 'ful')"},
  {"YawAbovePi", "goal:\n  yaw: 3.5\ncontroller:\n  model: full\n", {},
   "bad.yaml:2:8: goal.yaw: out of range (expected a value in [-3.141592653589793, 3.141592653589793] rad, got 3.5)"},
  {"YawBelowMinusPi", "goal:\n  yaw: -4\ncontroller:\n  model: full\n", {},
   "bad.yaml:2:8: goal.yaw: out of range (expected a value in [-3.141592653589793, 3.141592653589793] rad, got -4)"},
  {"YawWithPaperModel", "goal:\n  yaw: 0.5\ncontroller:\n  model: paper\n", {},
   "bad.yaml:2:8: goal.yaw: yaw goal without a yaw state (expected 0 unless controller.model is full, got 0.5)"},
  {"YawWithDefaultModel", "goal:\n  yaw: 0.5\n", {},
   "bad.yaml:2:8: goal.yaw: yaw goal without a yaw state (expected 0 unless controller.model is full, got 0.5)"},
  {"OverrideYawWithPaperModel", "{}", {"goal.yaw=0.5"},
   "--set:1:10: goal.yaw: yaw goal without a yaw state (expected 0 unless controller.model is full, got 0.5)"},
  // controller.type: nmpc and controller.nmpc.*.
  {"NmpcWithDefaultModel", "controller:\n  type: nmpc\n", {},
   "bad.yaml:2:9: controller.type: the nmpc controller needs the 12-state model (expected controller.model: full, got paper)"},
  {"NmpcWithPaperModel", "controller:\n  type: nmpc\n  model: paper\n", {},
   "bad.yaml:3:10: controller.model: the nmpc controller needs the 12-state model (expected controller.model: full, got paper)"},
  {"NmpcWithTiltCompensation", "controller:\n  type: nmpc\n  model: full\n  tilt_compensation: true\n", {},
   "bad.yaml:4:22: controller.tilt_compensation: tilt compensation with the nmpc controller, whose nonlinear model tilts "
   "the thrust itself (expected false with controller.type: nmpc, got true)"},
  {"NmpcWithAttitudeCompensation", "controller:\n  type: nmpc\n  model: full\n  attitude_compensation: true\n", {},
   "bad.yaml:4:26: controller.attitude_compensation: attitude compensation with the nmpc controller, whose nonlinear "
   "model is the rigid body itself (expected false with controller.type: nmpc, got true)"},
  {"AttitudeCompensationWithPaperModel", "controller:\n  attitude_compensation: true\n", {},
   "bad.yaml:2:26: controller.attitude_compensation: attitude compensation needs the yaw and its rate in the model "
   "(expected controller.model: full, got paper)"},
  {"NmpcZeroSubsteps", "controller:\n  type: nmpc\n  model: full\n  nmpc:\n    substeps: 0\n", {},
   "bad.yaml:5:15: controller.nmpc.substeps: out of range (expected 1 to 100, got 0)"},
  {"NmpcIterationsWithIpopt", "controller:\n  type: nmpc\n  model: full\n  nmpc:\n    solver: ipopt\n    iterations: 3\n", {},
   "bad.yaml:6:17: controller.nmpc.iterations: SQP iterations with the Ipopt NLP solver, which iterates to convergence "
   "(expected 1 with controller.nmpc.solver: ipopt, got 3)"},
  {"NmpcIpoptWithFaults", "controller:\n  type: nmpc\n  model: full\n  nmpc: {solver: ipopt}\n  fault_injection: {fraction: 0.1}\n", {},
   "bad.yaml:5:31: controller.fault_injection.fraction: fault injection with the Ipopt NLP solver, which solves no QP "
   "to corrupt (expected 0 with controller.nmpc.solver: ipopt, got 0.1)"},
  {"NmpcUnknownSolver", "controller:\n  nmpc:\n    solver: sqp\n", {},
   "bad.yaml:3:13: controller.nmpc.solver: unknown value (expected rti or ipopt, got 'sqp')"},
  {"OverrideNmpcIterations", "{}", {"controller.nmpc.iterations=1000"},
   "--set:1:28: controller.nmpc.iterations: out of range (expected 1 to 100, got 1000)"},
  // Observer eigenvalues.
  {"EigenvalueOutsideUnitCircle",
   "observer:\n  eigenvalues: [-0.1, -0.1, -0.1, -0.03, -0.03, -0.03, 0.3, 0.3, 0.6, 1.2, -0.05, -0.05, -0.05]\n", {},
   "bad.yaml:2:71: observer.eigenvalues.9: eigenvalue outside the unit circle (expected |lambda| < 1, got |1.2| = 1.2)"},
  {"ComplexEigenvalueOnUnitCircle",
   "observer:\n  eigenvalues: [-0.1, -0.1, -0.1, -0.03, -0.03, -0.03, [0.6, 0.8], [0.6, -0.8], 0.6, 0.6, -0.05, -0.05, -0.05]\n", {},
   "bad.yaml:2:56: observer.eigenvalues.6: eigenvalue outside the unit circle (expected |lambda| < 1, got |[0.6, 0.8]| = 1)"},
  {"WrongNumberOfEigenvalues",
   "observer:\n  eigenvalues: [-0.1, -0.1, -0.1, -0.03, -0.03, -0.03, 0.3, 0.3, 0.6, 0.6, -0.05, -0.05]\n", {},
   "bad.yaml:2:16: observer.eigenvalues: wrong number of eigenvalues (expected 13, got 12)"},
  {"UnpairedComplexEigenvalue",
   "observer:\n  eigenvalues: [-0.1, -0.1, -0.1, -0.03, -0.03, -0.03, [0.3, 0.2], 0.3, 0.6, 0.6, -0.05, -0.05, -0.05]\n", {},
   "bad.yaml:2:56: observer.eigenvalues.6: complex eigenvalue without its conjugate (expected [0.3, -0.2] as the "
   "next entry, got 0.3)"},
  {"ComplexEigenvalueLast",
   "observer:\n  eigenvalues: [-0.1, -0.1, -0.1, -0.03, -0.03, -0.03, 0.3, 0.3, 0.6, 0.6, -0.05, -0.05, [0.1, 0.1]]\n", {},
   "bad.yaml:2:90: observer.eigenvalues.12: complex eigenvalue without its conjugate (expected [0.1, -0.1] as the "
   "next entry, got the end of the list)"},
  {"TimeVaryingGainWithoutKalman", "observer:\n  kalman:\n    gain: time_varying\n", {},
   "bad.yaml:3:11: observer.kalman.gain: time-varying gain without the Kalman design (expected observer.design: "
   "kalman, got observer.design: place)"},
  {"EigenvalueBadShape", "observer:\n  eigenvalues: [[0.1, 0.2, 0.3]]\n", {},
   "bad.yaml:2:17: observer.eigenvalues.0: wrong length (expected a number or a [re, im] list, got a list of 3)"},
  // Documents and syntax.
  {"EmptyFile", "", {}, "bad.yaml:1:1: empty scenario (expected a mapping of keys, got no content)"},
  {"OnlyComments", "# nothing here\n\n", {}, "bad.yaml:1:1: empty scenario (expected a mapping of keys, got no content)"},
  {"ParseError", "vehicle:\n  mass: [1, 2\n", {}, "bad.yaml:3:1: YAML syntax error: end of sequence flow not found"},
  {"BadIndentation", "vehicle:\n  mass: 1\n radius: 2\n", {}, "bad.yaml:3:2: YAML syntax error: end of map not found"},
  // yaml-cpp 0.7 alone would load these as name "abc seed: 3 " (found by the hostile corpus).
  {"UnterminatedQuote", "name: \"abc\nseed: 3\n", {},
   "bad.yaml:1:7: name: unterminated quoted string (expected a closing \", got the end of the text)"},
  {"UnterminatedSingleQuote", "seed: 3\nname: 'it''s\n", {},
   "bad.yaml:2:7: name: unterminated quoted string (expected a closing ', got the end of the text)"},
  {"Alias", "vehicle:\n  mass: &m 1\n  arm_length: *m\n", {},
   "bad.yaml:3:15: vehicle.arm_length: aliases are not supported (expected an explicit value, got alias '*m')"},
  {"UndefinedAlias", "duration: *nope\n", {},
   "bad.yaml:1:11: aliases are not supported (expected an explicit value, got an alias to an undefined anchor)"},
  {"DeepFlowNesting", std::string(100000, '['), {},
   "bad.yaml:1:65: nesting too deep (expected at most 64 nested maps and lists, got more)"},
  {"DeepBlockNesting", nested_blocks(100), {},
   "bad.yaml:65:129: nesting too deep (expected at most 64 nested maps and lists, got more)"},
  {"BinaryGarbage", std::string("\xff\xfe\x00\x01garbage\x9c", 11), {},
   "bad.yaml:1:1: invalid UTF-8 (expected UTF-8 text, got byte 0xff)"},
  {"NulByte", std::string("name: a\0b\n", 10), {}, "bad.yaml:1:8: NUL byte (expected UTF-8 text, got byte 0x00)"},
  {"TruncatedUtf8", "seed: 1\nname: caf\xc3\n", {}, "bad.yaml:2:10: invalid UTF-8 (expected UTF-8 text, got byte 0xc3)"},
  {"ControlCharacter", "name: x\x01y\n", {},
   "bad.yaml:1:8: control character (expected printable UTF-8 text, got byte 0x01)"},
  {"MultipleDocuments", "seed: 1\n---\nseed: 2\n", {},
   "bad.yaml:2:1: multiple YAML documents (expected a single document, got a second one starting here)"},
  // --set overrides: source "--set", line = override index (1-based), column = 1 + byte offset.
  {"OverrideUnknownKey", "{}", {"controller.stage1.horizn=5"},
   "--set:1:19: controller.stage1.horizn: unknown key (expected one of horizon; did you mean 'horizon'?)"},
  {"OverrideOutOfRange", "{}", {"seed=2", "vehicle.mass=-1"},
   "--set:2:14: vehicle.mass: out of range (expected > 0 kg, got -1)"},
  {"OverrideWrongLength", "{}", {"goal.position=[1,2]"},
   "--set:1:15: goal.position: wrong length (expected a list of 3 numbers, got a list of 2)"},
  {"OverrideWrongType", "{}", {"controller.stage1.horizon=ten"},
   "--set:1:27: controller.stage1.horizon: wrong type (expected an integer, got 'ten')"},
  {"OverrideIndexIntoEmptyList", "{}", {"obstacles.0.radius=1"},
   "--set:1:11: obstacles.0: index out of range (expected no index: the list is empty, got 0)"},
  {"OverrideIndexOutOfRange", "obstacles: [{center: [5, 5], radius: 1}]", {"obstacles.3.radius=1"},
   "--set:1:11: obstacles.3: index out of range (expected an index 0 to 0, got 3)"},
  {"OverrideNotAnIndex", "{}", {"observer.eigenvalues.x=0.1"},
   "--set:1:22: observer.eigenvalues.x: not a list index (expected an index 0 to 12, got 'x')"},
  {"OverrideEigenvalueOutside", "{}", {"controller.solver=riccati", "observer.eigenvalues.3=1.5"},
   "--set:2:24: observer.eigenvalues.3: eigenvalue outside the unit circle (expected |lambda| < 1, got |1.5| = 1.5)"},
  {"OverrideNoEquals", "{}", {"vehicle.mass"},
   "--set:1:1: malformed override (expected key.path=value, got 'vehicle.mass')"},
  {"OverrideNoKey", "{}", {"=3"}, "--set:1:1: missing key path (expected key.path=value, got '=3')"},
  {"OverrideEmptySegment", "{}", {"vehicle..mass=3"},
   "--set:1:9: vehicle: empty key in key path (expected key.path=value, got 'vehicle..mass')"},
  {"OverrideSubKeyOfValue", "{}", {"vehicle.mass.x=3"},
   "--set:1:14: vehicle.mass.x: unknown key (expected no sub-key: 'vehicle.mass' takes a single value, got 'x')"},
  {"OverrideParseError", "{}", {"vehicle.mass=[1, 2"}, "--set:1:14: YAML syntax error: end of sequence flow not found"},
  {"OverrideEmptyValue", "{}", {"vehicle.mass="}, "--set:1:14: vehicle.mass: wrong type (expected a number, got null)"},
  {"OverrideLineBreak", "{}", {"name=a\nb"}, "--set:1:7: control character (expected printable UTF-8 text, got byte 0x0a)"},
  {"OverrideMovesStartIntoObstacle", "obstacles: [{center: [0.5, 2], radius: 0.5}]", {"start.position.1=1.5"},
   "--set:1:18: start.position: inside inflated obstacle 0 (expected an x-y distance from (0.5, 2) of at least "
   "0.9 m = radius + vehicle.radius + controller.obstacle_margin, got 0.7071 m)"},
};
// clang-format on

class Rejection : public testing::TestWithParam<BadInput> {};

TEST_P(Rejection, ExactOneLineMessage) {
  const BadInput& bad = GetParam();
  const std::string message = error_of(bad.yaml, bad.overrides);
  EXPECT_EQ(message, bad.message);
  EXPECT_EQ(message.find('\n'), std::string::npos);
}

INSTANTIATE_TEST_SUITE_P(Scenario, Rejection, testing::ValuesIn(kBadInputs),
                         [](const testing::TestParamInfo<BadInput>& info) { return std::string(info.param.name); });

TEST(RejectionDetails, ErrorCarriesItsParts) {
  try {
    load_scenario_string("vehicle:\n  mass: -1\n", "parts.yaml");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.source(), "parts.yaml");
    EXPECT_EQ(e.line(), 2);
    EXPECT_EQ(e.column(), 9);
    EXPECT_EQ(e.key_path(), "vehicle.mass");
    EXPECT_EQ(e.message(), "out of range (expected > 0 kg, got -1)");
  }
}

TEST(RejectionDetails, MissingFile) {
  try {
    load_scenario_file("/nonexistent/quadmpc.yaml");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "/nonexistent/quadmpc.yaml:0:0: cannot open scenario (expected a readable file, got: No such file "
                 "or directory)");
  }
}

TEST(RejectionDetails, ValidateScenarioBuiltInCode) {
  Scenario s;
  s.vehicle.mass = std::numeric_limits<double>::quiet_NaN();
  try {
    validate_scenario(s, "code");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "code:0:0: vehicle.mass: non-finite number (expected a finite number, got .nan)");
  }
  s = Scenario{};
  s.observer.eigenvalues.pop_back();
  EXPECT_THROW(validate_scenario(s, "code"), InputError);
  EXPECT_NO_THROW(validate_scenario(Scenario{}, "code"));
  EXPECT_NO_THROW(validate_scenario(default_scenario(), "code"));
}

TEST(RejectionDetails, LongValuesAreShortened) {
  const std::string message = error_of("vehicle:\n  mass: " + std::string(5000, 'x') + "\n", {});
  EXPECT_EQ(message, "bad.yaml:2:9: vehicle.mass: wrong type (expected a number, got '" + std::string(40, 'x') + "...')");
}

}  // namespace
}  // namespace quadmpc
