// The mutation campaign: real recordings and files of every format swh reads, mutated as disks,
// cables and other labs' software damage them — cut short, bytes changed, length and count
// fields set to extremes, text made invalid UTF-8 — and run through every command that reads
// them. Any command may refuse a mutant, with a message and an exit code; none may end in an
// internal error (exit 70), a crash, a hang (10 s), JSON that does not parse, or a store that
// `store check --rehash` finds damaged after a refused ingest.
//
// Each command runs in-process (apps/swh/every_command.cpp) in a fork of a worker, so that a
// mutant costs the command and not a program's start-up. Mutant i is a function of the seed and
// i alone: the report is the same for any number of jobs.
//
//   swh-mutation-campaign --work /tmp/c --mutants 2000 --seed 1 --jobs 2
//   swh-mutation-campaign --work /tmp/c --hours 1 --failures fixtures/mutants
//   swh-mutation-campaign --work /tmp/c --replay fixtures/mutants
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "apps/swh/cli.hpp"
#include "core/json_text.hpp"
#include "core/random.hpp"
#include "store/store.hpp"
#include "support/run_program.hpp"
#include "swh/enum_names.hpp"

namespace fs = std::filesystem;

namespace {

constexpr int kTimeoutSeconds = 10;
constexpr int kStoreDamaged = 98;  // a child's own exit code: the store failed its check

enum class Format { c3d, bvh, wav, mov, textgrid, eaf, grammar, context, unitdb };

const std::map<std::string, Format> kExtensions = {
    {".c3d", Format::c3d},      {".bvh", Format::bvh},         {".wav", Format::wav},
    {".mov", Format::mov},      {".dv", Format::mov},          {".textgrid", Format::textgrid},
    {".eaf", Format::eaf},      {".grammar", Format::grammar}, {".json", Format::context},
    {".sqlite", Format::unitdb}};

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::optional<Format> format_of(const fs::path& p) {
  auto it = kExtensions.find(lower(p.extension().string()));
  if (it == kExtensions.end()) return std::nullopt;
  return it->second;
}

bool is_text(Format f) {
  return f == Format::textgrid || f == Format::eaf || f == Format::grammar ||
         f == Format::context || f == Format::bvh;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void spit(const fs::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary | std::ios::trunc) << bytes;
}

// ---- the world the commands run in ------------------------------------------------------

// A capture day made by swh itself: the tutor script simulated, ingested, aligned, proposed,
// confirmed and built into a unit database; one take exported for review.
struct World {
  fs::path root;
  fs::path store, units, context, grammar, textgrid, eaf;
  fs::path sim;
};

// Runs `swh ARGS` as a program, its output appended to `log`; whether it ended in 0 or 5 (a
// flagged sync, a suspect alignment: the world is still usable).
bool run_swh_program(const std::string& binary, std::vector<std::string> args,
                     const std::string& log) {
  args.insert(args.begin(), binary);
  const swh::testing::ProgramResult r = swh::testing::run_program(args);
  std::ofstream(log, std::ios::app) << r.out << r.err;
  return r.exit_code == 0 || r.exit_code == 5;
}

std::vector<std::string> session_create(const fs::path& grammar, const fs::path& store) {
  return {"session",      "create", "day1",           "--grammar",   grammar.string(),
          "--renditions", "1",      "--mocap-origin", "00:00:00:00", "--store=" + store.string()};
}

World make_world(const fs::path& root, const std::string& swh, const std::string& fixtures) {
  World w;
  w.root = root;
  w.sim = root / "sim";
  w.store = root / "store";
  w.units = root / "units.sqlite";
  w.grammar = fs::path(fixtures) / "grammars" / "tutor.grammar";
  const std::string log = (root / "world.log").string();
  fs::create_directories(root);
  if (fs::exists(w.units) && fs::exists(root / "review" / "L001_T01.eaf")) {
    // Made by an earlier run of the campaign in this folder.
  } else {
    fs::remove_all(w.sim);
    fs::remove_all(w.store);
    const std::string store = "--store=" + w.store.string();
    const std::vector<std::vector<std::string>> steps = {
        {"simulate", "--grammar", w.grammar.string(), "--out", w.sim.string(), "--renditions", "1"},
        session_create(w.grammar, w.store),
        {"ingest", (w.sim / "S01_L001_T01").string(), (w.sim / "S01_L002_T01").string(),
         (w.sim / "S01_L003_T01").string(), (w.sim / "S01_L004_T01").string(), "--session", "day1",
         store},
        {"align", "--session", "day1", store},
        {"propose", "--session", "day1", store},
        {"review", "auto-confirm", "--session", "day1", "--classes-from", w.sim.string(), store},
        {"db", "build", "--out", w.units.string(), store},
        {"review", "export", "-s", "day1", "--take", "L001_T01", "--out",
         (root / "review").string(), store},
        {"review", "export", "-s", "day1", "--take", "L001_T01", "--format", "eaf", "--out",
         (root / "review").string(), store}};
    for (const std::vector<std::string>& step : steps) {
      if (!run_swh_program(swh, step, log)) {
        std::cerr << "swh-mutation-campaign: making the world failed at `swh " << step[0] << " "
                  << step[1] << "` (see " << log << ")\n";
        std::exit(2);
      }
    }
  }
  w.textgrid = root / "review" / "L001_T01.TextGrid";
  w.eaf = root / "review" / "L001_T01.eaf";
  // The first context of the tutor's list, as a file.
  std::ifstream contexts(fs::path(fixtures) / "grammars" / "tutor-contexts.jsonl");
  std::string first;
  std::getline(contexts, first);
  w.context = root / "context.json";
  spit(w.context, first);
  return w;
}

// ---- seeds ----------------------------------------------------------------------------

std::vector<fs::path> seeds(const World& w, const std::string& shared,
                            const std::string& fixtures) {
  std::vector<fs::path> out;
  auto add_folder = [&](const fs::path& folder, std::uintmax_t largest) {
    if (!fs::is_directory(folder)) return;
    std::vector<fs::path> found;
    for (const auto& e : fs::directory_iterator(folder))
      if (e.is_regular_file() && format_of(e.path()) && e.file_size() <= largest)
        found.push_back(e.path());
    std::sort(found.begin(), found.end());
    out.insert(out.end(), found.begin(), found.end());
  };
  constexpr std::uintmax_t kLargest = 2'500'000;  // keeps a mutant's commands quick
  add_folder(fs::path(shared) / "c3d", kLargest);
  add_folder(fs::path(shared) / "bwf", kLargest);
  add_folder(fs::path(shared) / "eaf", kLargest);
  add_folder(fs::path(shared) / "pitch", kLargest);
  add_folder(fs::path(shared) / "speech" / "timit-fvmh0", kLargest);
  add_folder("/usr/share/doc/dart/data/c3d", kLargest);
  add_folder("/usr/share/assimp/models/BVH", 600'000);
  add_folder(w.sim / "S01_L001_T01", kLargest);
  add_folder(fs::path(fixtures) / "grammars", kLargest);
  out.push_back(w.textgrid);
  out.push_back(w.eaf);
  out.push_back(w.context);
  out.push_back(w.units);
  return out;
}

// ---- mutations ------------------------------------------------------------------------

struct Mutant {
  std::string bytes;
  std::string how;  // "truncated at 1234", "3 bytes changed from 512", ...
};

Mutant mutate(const std::string& original, bool text, swh::Random& random) {
  Mutant m{original, ""};
  std::string& b = m.bytes;
  if (b.empty()) {
    m.how = "empty";
    return m;
  }
  auto at = [&](std::size_t limit) { return static_cast<std::size_t>(random.below(limit)); };
  // Headers hold the counts and offsets that matter most: half the changes fall there.
  auto place = [&]() {
    return random.below(2) == 0 ? at(std::min<std::size_t>(b.size(), 4096)) : at(b.size());
  };
  switch (random.below(text ? 6 : 4)) {
    case 0: {
      const std::size_t keep = at(b.size());
      b.resize(keep);
      m.how = "truncated at byte " + std::to_string(keep);
      break;
    }
    case 1: {
      const std::size_t start = place();
      const std::size_t n = 1 + at(8);
      for (std::size_t k = 0; k < n && start + k < b.size(); ++k)
        b[start + k] = static_cast<char>(random.below(256));
      m.how = std::to_string(n) + " bytes changed from byte " + std::to_string(start);
      break;
    }
    case 2: {
      // A 16- or 32-bit field set to an extreme.
      static constexpr std::uint32_t kExtremes[] = {
          0, 1, 0x7f, 0x80, 0xff, 0x7fff, 0x8000, 0xffff, 0x7fffffff, 0x80000000, 0xffffffff};
      const std::uint32_t value = kExtremes[random.below(std::size(kExtremes))];
      const std::size_t width = random.below(2) == 0 ? 2 : 4;
      const std::size_t start = place() & ~(width - 1);
      for (std::size_t k = 0; k < width && start + k < b.size(); ++k)
        b[start + k] =
            static_cast<char>((value >> (8 * (random.below(2) ? k : width - 1 - k))) & 0xff);
      m.how = std::to_string(8 * width) + "-bit field at byte " + std::to_string(start) +
              " set to " + std::to_string(value);
      break;
    }
    case 3: {
      // A block repeated or removed: counts no longer match the data.
      const std::size_t start = at(b.size());
      const std::size_t n = std::min<std::size_t>(b.size() - start, 1 + at(512));
      if (random.below(2) == 0) {
        b.insert(start, b.substr(start, n));
        m.how = std::to_string(n) + " bytes at byte " + std::to_string(start) + " repeated";
      } else {
        b.erase(start, n);
        m.how = std::to_string(n) + " bytes at byte " + std::to_string(start) + " removed";
      }
      break;
    }
    case 4: {
      // Invalid UTF-8 where text is.
      const std::size_t start = at(b.size());
      static const char* kBad[] = {"\xff", "\xc3", "\xe9", "\xed\xa0\x80", "\xf8\x88\x80\x80",
                                   "\x80"};
      const std::string bad = kBad[random.below(std::size(kBad))];
      b.insert(start, bad);
      m.how = "invalid UTF-8 inserted at byte " + std::to_string(start);
      break;
    }
    default: {
      // A line removed or doubled.
      std::vector<std::size_t> starts = {0};
      for (std::size_t i = 0; i < b.size(); ++i)
        if (b[i] == '\n' && i + 1 < b.size()) starts.push_back(i + 1);
      const std::size_t line = at(starts.size());
      const std::size_t begin = starts[line];
      const std::size_t end = line + 1 < starts.size() ? starts[line + 1] : b.size();
      if (random.below(2) == 0) {
        b.erase(begin, end - begin);
        m.how = "line " + std::to_string(line + 1) + " removed";
      } else {
        b.insert(begin, b.substr(begin, end - begin));
        m.how = "line " + std::to_string(line + 1) + " doubled";
      }
    }
  }
  return m;
}

// ---- commands -------------------------------------------------------------------------

struct Command {
  std::vector<std::string> args;  // "{}" stands for the file
  bool json = true;               // --json: its output must parse
  bool ingest = false;            // a refused ingest must leave the store sound
};

// What reads each format. Costly commands run on a share of the mutants only (`every`).
struct Reader {
  Command command;
  int every = 1;
};

std::vector<Reader> readers(Format f, const World& w, const fs::path& scratch_store) {
  const std::string store = "--store=" + w.store.string();
  const std::string scratch = "--store=" + scratch_store.string();
  // Each mutant its own take, so that one stored earlier does not make the next a conflict.
  const Command ingest{
      {"ingest", "{}", "--session", "day1", "--line", "1", "--take", "{take}", "--json", scratch},
      true,
      true};
  switch (f) {
    case Format::c3d:
    case Format::bvh:
      return {{{{"probe", "{}", "--json"}}}, {{{"gestures", "{}", "--json"}}}, {ingest, 6}};
    case Format::wav:
      return {{{{"probe", "{}", "--json"}}},
              {{{"pitch", "{}", "--json"}}, 3},
              {ingest, 6},
              {{{"align", "{}", "--text", "one two three", "--json"}}, 100}};
    case Format::mov:
      return {{{{"probe", "{}", "--json"}}}, {ingest, 4}};
    case Format::textgrid:
      return {{{{"review", "import", "{}", "-s", "day1", "--take", "L001_T01", "-a", "campaign",
                 "--dry-run", "--json", store}}},
              {{{"align", "eval", w.textgrid.string(), "{}", "--json"}}}};
    case Format::eaf:
      return {{{{"review", "import", "{}", "-s", "day1", "--take", "L001_T01", "-a", "campaign",
                 "--dry-run", "--json", store}}}};
    case Format::grammar:
      return {{{{"grammar", "check", "{}", "--json"}}},
              {{{"grammar", "count", "{}", "--json"}}},
              {{{"grammar", "script", "{}"}, false}, 2}};
    case Format::context:
      return {{{{"grammar", "generate", w.grammar.string(), "--context", "{}", "--json"}}},
              {{{"synth", "plan", "--db", w.units.string(), "--context", "{}", "--json"}}, 2}};
    case Format::unitdb:
      return {{{{"db", "info", "{}", "--json"}}},
              {{{"synth", "plan", "--db", "{}", "--context", w.context.string(), "--json"}}, 2}};
  }
  return {};
}

enum class Outcome { accepted, refused, internal_error, crash, hang, bad_json, store_damaged };
constexpr swh::EnumNames<Outcome, 7> kOutcomeNames{
    "outcome",
    {"accepted", "refused", "internal error", "crash", "hang", "bad JSON", "store damaged"}};
bool is_failure(Outcome o) {
  return o != Outcome::accepted && o != Outcome::refused;
}

struct Run {
  Outcome outcome;
  int exit_code = 0;
  double seconds = 0;
  std::string detail;  // the end of its standard error
};

bool json_parses(const std::string& text) {
  return !nlohmann::json::parse(text, nullptr, false).is_discarded();
}

// Runs `swh ARGS` in a fork of this process, its output into files beside the mutant.
Run run_command(const Command& command, const fs::path& file, std::size_t index,
                const fs::path& scratch_store) {
  std::vector<std::string> args = {"swh"};
  for (const std::string& a : command.args)
    args.push_back(a == "{}" ? file.string() : a == "{take}" ? std::to_string(1 + index % 99) : a);
  const fs::path out = file.string() + ".out", err = file.string() + ".err";
  std::cout.flush();
  std::fflush(nullptr);
  const auto started = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int in = ::open("/dev/null", O_RDONLY);
    ::dup2(o, 1), ::dup2(e, 2), ::dup2(in, 0);
    ::alarm(kTimeoutSeconds);
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    int code = swh::cli::run_every_command(static_cast<int>(args.size()), argv.data());
    std::cout.flush();
    std::fflush(nullptr);
    if (command.ingest && code != 0 && code != 5) {
      try {
        swh::store::Store store =
            swh::store::Store::open(scratch_store.string(), swh::store::Store::Mode::read_only);
        if (!store.check(true).sound()) code = kStoreDamaged;
      } catch (const std::exception& x) {
        std::fprintf(stderr, "store check: %s\n", x.what());
        code = kStoreDamaged;
      }
    }
    ::_exit(code);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  Run r{Outcome::refused,
        0,
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count(),
        {}};
  const std::string error_text = slurp(err);
  r.detail = error_text.substr(error_text.size() > 400 ? error_text.size() - 400 : 0);
  if (WIFSIGNALED(status)) {
    r.outcome = WTERMSIG(status) == SIGALRM ? Outcome::hang : Outcome::crash;
    r.exit_code = -WTERMSIG(status);
  } else {
    r.exit_code = WEXITSTATUS(status);
    if (r.exit_code == swh::cli::kInternal) {
      r.outcome = Outcome::internal_error;
    } else if (r.exit_code == kStoreDamaged) {
      r.outcome = Outcome::store_damaged;
    } else if (command.json && r.exit_code == 0) {
      r.outcome = json_parses(slurp(out)) ? Outcome::accepted : Outcome::bad_json;
    } else if (command.json && r.exit_code != 2 && !json_parses(error_text) &&
               !json_parses(slurp(out))) {
      // Under --json a refusal is a JSON object on standard error, or a report on standard
      // output (a flagged sync, commands that go on past a failure); usage errors (2) are
      // CLI11's text.
      r.outcome = Outcome::bad_json;
    } else {
      r.outcome = r.exit_code == 0 ? Outcome::accepted : Outcome::refused;
    }
  }
  fs::remove(out);
  fs::remove(err);
  return r;
}

// ---- the campaign ---------------------------------------------------------------------

struct Result {
  std::size_t index = 0;
  std::string seed, how, command;
  Run run;
};

std::string command_text(const Command& c) {
  std::string t = "swh";
  for (const std::string& a : c.args)
    t += " " + (a.rfind("--store=", 0) == 0 ? std::string("--store=…") : a);
  return t;
}

void make_scratch_store(const fs::path& store, const World& w, const std::string& swh) {
  fs::remove_all(store);
  if (!run_swh_program(swh, session_create(w.grammar, store),
                       (store.parent_path() / "scratch.log").string())) {
    std::cerr << "swh-mutation-campaign: cannot make the scratch store " << store << "\n";
    std::exit(2);
  }
}

// What the campaign runs: mutants first … first + count − 1 of `inputs` (or for `hours`), or
// the inputs as they are; failing inputs are kept in `failures`.
struct Plan {
  std::size_t first = 0, count = 0, jobs = 1;
  std::optional<double> hours;
  std::uint64_t seed = 1;
  std::vector<fs::path> inputs;
  bool mutating = true;
  fs::path failures;
};

// One worker's share of the mutants: those with index % jobs == job, written as JSON lines.
void work(std::size_t job, const Plan& plan, const World& w, const std::string& swh,
          const fs::path& folder, const fs::path& results) {
  const auto& [first, count, jobs, hours, seed, inputs, mutating, failures] = plan;
  fs::create_directories(folder);
  const fs::path scratch = folder / "store";
  make_scratch_store(scratch, w, swh);
  std::ofstream out(results);
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(hours.value_or(0) * 3600.0);
  std::map<fs::path, std::string> originals;
  std::size_t ingests = 0;
  for (std::size_t i = first + job;; i += jobs) {
    if (hours ? std::chrono::steady_clock::now() >= deadline : i >= first + count) break;
    swh::Random random = swh::Random::stream(seed, i);
    const fs::path& input = inputs[mutating ? random.below(inputs.size()) : i];
    const Format format = *format_of(input);
    Mutant m;
    if (mutating) {
      auto [it, fresh] = originals.try_emplace(input);
      if (fresh) it->second = slurp(input);
      m = mutate(it->second, is_text(format), random);
    } else {
      m = {slurp(input), "as it is"};
    }
    const fs::path file =
        folder / ("mutant-" + std::to_string(i) + lower(input.extension().string()));
    spit(file, m.bytes);
    for (const Reader& reader : readers(format, w, scratch)) {
      if (mutating && random.below(static_cast<std::uint64_t>(reader.every)) != 0) continue;
      if (reader.command.ingest && ++ingests % 40 == 0) make_scratch_store(scratch, w, swh);
      const Run run = run_command(reader.command, file, i, scratch);
      nlohmann::json line = {{"index", i},
                             {"seed", input.string()},
                             {"how", m.how},
                             {"command", command_text(reader.command)},
                             {"outcome", kOutcomeNames[run.outcome]},
                             {"exit_code", run.exit_code},
                             {"seconds", run.seconds}};
      if (is_failure(run.outcome)) line["detail"] = run.detail;
      out << swh::json_text(line) << "\n";
      if (is_failure(run.outcome))
        fs::copy_file(file, failures / file.filename(), fs::copy_options::overwrite_existing);
    }
    fs::remove(file);
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"The mutation campaign: swh's readers and commands against damaged real files"};
  std::string work_folder, failures, replay, shared = SWH_SHARED_FIXTURES,
                                             fixtures = SWH_PROJECT_FIXTURES, swh = SWH_BINARY;
  Plan plan;
  plan.count = 2000;
  plan.jobs = 2;
  app.add_option("--work", work_folder, "a folder for the world and the mutants")->required();
  app.add_option("--mutants", plan.count, "how many mutants")->capture_default_str();
  app.add_option("--first", plan.first, "the index of the first mutant (to go on from a campaign)");
  app.add_option("--hours", plan.hours, "run for this long instead of a number of mutants");
  app.add_option("--seed", plan.seed, "the campaign's seed")->capture_default_str();
  app.add_option("--jobs,-j", plan.jobs, "worker processes")->capture_default_str();
  app.add_option("--failures", failures,
                 "copy every failing input here (e.g. fixtures/mutants; default WORK/failures)");
  app.add_option("--replay", replay, "run every file of this folder as it is, unmutated");
  app.add_option("--swh", swh, "the swh to test (a copy keeps a long campaign apart from rebuilds)")
      ->capture_default_str();
  app.footer(
      "Examples:\n  swh-mutation-campaign --work /tmp/c --mutants 2000\n"
      "  swh-mutation-campaign --work /tmp/c --hours 1 --failures fixtures/mutants\n"
      "  swh-mutation-campaign --work /tmp/c --replay fixtures/mutants\n"
      "Exit code 0 when no command failed (refusals are fine), 1 otherwise, 2 for a campaign "
      "that could not start.");
  CLI11_PARSE(app, argc, argv);
  const std::size_t jobs = plan.jobs = std::max<std::size_t>(plan.jobs, 1);

  const fs::path root = fs::absolute(work_folder);
  plan.failures = failures.empty() ? root / "failures" : fs::absolute(failures);
  fs::create_directories(plan.failures);
  const World w = make_world(root / "world", swh, fixtures);
  plan.mutating = replay.empty();
  if (plan.mutating) {
    plan.inputs = seeds(w, shared, fixtures);
  } else {
    for (const auto& e : fs::directory_iterator(replay))
      if (e.is_regular_file() && format_of(e.path())) plan.inputs.push_back(e.path());
    std::sort(plan.inputs.begin(), plan.inputs.end());
    plan.first = 0;
    plan.count = plan.inputs.size();
    plan.hours.reset();
  }
  std::cerr << "swh-mutation-campaign: " << plan.inputs.size() << " inputs, "
            << (plan.hours ? std::to_string(*plan.hours) + " h"
                           : std::to_string(plan.count) + " mutants")
            << ", " << jobs << " jobs, seed " << plan.seed << "\n";

  std::vector<pid_t> workers;
  for (std::size_t job = 0; job < jobs; ++job) {
    std::fflush(nullptr);
    const pid_t pid = ::fork();
    if (pid == 0) {
      work(job, plan, w, swh, root / ("job" + std::to_string(job)),
           root / ("results-" + std::to_string(job) + ".jsonl"));
      ::_exit(0);
    }
    workers.push_back(pid);
  }
  bool workers_ok = true;
  for (pid_t pid : workers) {
    int status = 0;
    ::waitpid(pid, &status, 0);
    workers_ok = workers_ok && WIFEXITED(status) && WEXITSTATUS(status) == 0;
  }

  std::vector<nlohmann::json> all;
  for (std::size_t job = 0; job < jobs; ++job) {
    std::ifstream in(root / ("results-" + std::to_string(job) + ".jsonl"));
    for (std::string line; std::getline(in, line);) all.push_back(nlohmann::json::parse(line));
  }
  std::stable_sort(all.begin(), all.end(), [](const nlohmann::json& a, const nlohmann::json& b) {
    return a["index"].get<std::size_t>() < b["index"].get<std::size_t>();
  });
  std::map<std::string, std::size_t> outcomes;
  std::set<std::size_t> mutant_indexes;
  std::size_t failed = 0;
  std::ofstream report(root / "report.jsonl");
  for (const nlohmann::json& r : all) {
    report << swh::json_text(r) << "\n";
    ++outcomes[r["outcome"].get<std::string>()];
    mutant_indexes.insert(r["index"].get<std::size_t>());
    if (r.contains("detail")) {
      ++failed;
      std::cerr << "FAILED " << r["outcome"].get<std::string>() << ": "
                << r["command"].get<std::string>() << " on mutant " << r["index"] << " of "
                << r["seed"].get<std::string>() << " (" << r["how"].get<std::string>() << ")\n  "
                << r["detail"].get<std::string>() << "\n";
    }
  }
  std::cout << mutant_indexes.size() << " inputs, " << all.size() << " command runs:";
  for (const auto& [name, n] : outcomes) std::cout << " " << n << " " << name << ";";
  std::cout << " " << failed << " failures\n";
  std::cout << "report: " << (root / "report.jsonl").string() << "\n";
  if (!workers_ok) {
    std::cerr << "swh-mutation-campaign: a worker died\n";
    return 1;
  }
  return failed == 0 ? 0 : 1;
}
