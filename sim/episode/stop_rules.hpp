#pragma once
// StopRules: the rules that end a robot's episode, checked after every physics step, and
// EpisodeEnd, why an episode ended (the `end` measure). The rules and their precedence, the
// first that holds after a step ending the episode:
//   fall           the robot fell (its own fall rule, e.g. BipedData::fallen());
//   energy         the motors' work reached energy_budget (Paper III's E_i);
//   slow progress  Paper III's eq. 5: (F(i) + i_c) / t_i < (F_c + i_c) / i_c, F(i) the summed
//                  per-step progress (eq. 2's sum) after t_i steps;
//   coast          a window in which the robot was rigid closed with the feet more than
//                  coast_path further on (CoastMeter: such travel is the solver's artefact);
//   stall          the progress over the last progress window (ProgressWindow) fell below
//                  stall_progress once the window is full;
//   heading        the robot turned more than `heading` degrees from its start heading;
//   rest           the robot and its controller were at rest for rest_time;
//   time           max_time is up (episode_steps steps).
// A physics blow-up (kBlowUp) is not a rule: the episode's loop reports it when the step
// fails, before anything is measured. Every rule is off at its default.
//
// Use: StopRules rules(settings); then for each step < rules.steps(), after the physics step,
// fill an EpisodeSample (the fields of the rules that are on) and
// `if (const auto end = rules.after_step(sample)) break;`. A StopRules is a value: copy a
// fresh one for every episode (the rest rule counts steps).
#include <optional>
#include <string_view>

namespace evo::sim {

/// Why an episode ended; the values are the `end` measure's.
enum class EpisodeEnd {
  kTime = 1,
  kFall = 2,
  kEnergy = 3,
  kSlowProgress = 4,
  kBlowUp = 5,
  kCoast = 6,
  kStall = 7,
  kRest = 8,
  kHeading = 9,
};

/// The physics steps of an episode of `max_time` s at `time_step` s, rounded to the nearest.
long episode_steps(double max_time, double time_step);

/// The feet's path in a rigid window that ends an episode (StopRuleSettings::coast).
inline constexpr double kCoastStopPath = 0.01;  // m

/// The rules' parameters; every rule but time is off at its default.
struct StopRuleSettings {
  double max_time{0.0};       // s
  double time_step{0.01};     // s, the world's
  double energy_budget{0.0};  // J; 0 = none
  bool slow_progress{false};  // eq. 5, with:
  double slow_fc{20.0};       // F_c
  double slow_ic{1000.0};     // i_c
  bool coast{false};
  double coast_path{kCoastStopPath};  // m
  double stall_progress{0.0};         // m over the progress window; 0 = off
  double heading{0.0};                // degrees; 0 = off
  double rest_time{0.0};              // s; 0 = off
};

/// What the rules read after a step. A rule that is off does not read its fields.
struct EpisodeSample {
  long steps{0};                 // physics steps taken, this one included (eq. 5's t_i)
  bool fallen{false};            // fall
  double energy{0.0};            // J, the motors' work so far (energy)
  double progress_sum{0.0};      // m, eq. 5's F(i) (slow progress)
  double coasted{0.0};           // m, CoastMeter::update's return for this step (coast)
  double window_progress{0.0};   // m, ProgressWindow::progress() (stall)
  bool window_full{false};       // ProgressWindow::full() (stall)
  double heading_turn{0.0};      // rad from the start heading (heading; see reads_heading)
  bool at_rest{false};           // the robot and its controller at rest (rest; see reads_rest)
};

class StopRules {
 public:
  /// `path` names the settings in errors ("problem.lgp_biped26.stop").
  /// @throws InvalidInput naming the field ("problem.lgp_biped26.stop.time_step: ...") if a
  /// value is out of its range: time_step > 0, slow_ic > 0 (with slow_progress), the others
  /// finite and >= 0.
  explicit StopRules(const StopRuleSettings& settings, std::string_view path = "stop");

  /// The episode's length in steps (the time rule).
  long steps() const { return steps_; }
  /// Whether after_step reads EpisodeSample::heading_turn and ::at_rest: they are the costly
  /// fields to fill.
  bool reads_heading() const { return heading_limit_ > 0.0; }
  bool reads_rest() const { return rest_steps_needed_ > 0; }

  /// After a physics step: the first rule that holds (the precedence of the file comment),
  /// kTime once `sample.steps` reaches steps(), else nothing.
  std::optional<EpisodeEnd> after_step(const EpisodeSample& sample);

 private:
  StopRuleSettings settings_;
  long steps_{0};
  double heading_limit_{0.0};   // rad; 0 = off
  long rest_steps_needed_{0};   // 0 = off
  long rest_steps_{0};          // steps in a row at rest
};

}  // namespace evo::sim
