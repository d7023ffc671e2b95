// The game's interface (swh/character.hpp) over the unit library, the planner and realization.
#include <mutex>

#include "author/context.hpp"
#include "swh/character.hpp"
#include "synth/plan.hpp"
#include "synth/unit_library.hpp"
#include "synth/utterance.hpp"
#include "unitdb/unit_database.hpp"

namespace swh {

const char* version() {
  return SWH_VERSION_STRING;
}

struct Character::State {
  State(unitdb::UnitDatabase database)
      : file(std::move(database)), library(synth::UnitLibrary::load(file)) {}
  // Realization reads the units' samples and frames through one SQLite connection: calls take
  // turns on it.
  std::mutex reading;
  unitdb::UnitDatabase file;
  synth::UnitLibrary library;
};

Character::Character(std::unique_ptr<State> state) : state_(std::move(state)) {}
Character::Character(Character&&) noexcept = default;
Character& Character::operator=(Character&&) noexcept = default;
Character::~Character() = default;

Character Character::open(const std::string& unit_database) {
  return Character(std::make_unique<State>(unitdb::UnitDatabase::open(unit_database)));
}

std::string Character::grammar() const {
  std::lock_guard<std::mutex> lock(state_->reading);
  const unitdb::UnitNetwork network = state_->file.network();
  return network.grammar_name + " (" + network.grammar_sha256 + ")";
}

Utterance Character::say(const std::string& context_json, const SayOptions& options) const {
  const author::Context context = author::Context::parse(context_json, "the context");
  synth::PlanOptions plan_options;
  plan_options.strategy = options.selection;
  plan_options.seed = options.seed;
  synth::RealizeOptions realize;
  realize.speech.adjust_pitch = options.adjust_pitch;
  const synth::UtterancePlan plan = synth::plan_utterance(state_->library, context, plan_options);
  std::lock_guard<std::mutex> lock(state_->reading);
  return synth::utterance_of(synth::realize(state_->file, state_->library, plan, realize));
}

}  // namespace swh
