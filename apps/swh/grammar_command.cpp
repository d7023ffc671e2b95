// `swh grammar check | network | count | script | generate`: the script writer's commands.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "apps/swh/cli.hpp"
#include "author/generator.hpp"
#include "author/grammar.hpp"
#include "author/grammar_json.hpp"
#include "author/network.hpp"
#include "author/network_dot.hpp"
#include "author/path_count.hpp"
#include "author/script.hpp"
#include "core/file.hpp"
#include "core/json_text.hpp"
#include "core/subprocess.hpp"
#include "core/text.hpp"
#include "swh/error.hpp"

namespace swh::cli {
namespace {

using namespace swh::author;

// Loads and compiles, printing warnings to standard error (errors throw).
Network compile(const std::string& path, bool quiet) {
  GrammarCheck check = check_grammar(read_file(path), path);
  if (!quiet) {
    for (const Diagnostic& d : check.diagnostics) {
      if (d.severity == Diagnostic::Severity::warning) std::cerr << d.to_string() << "\n";
    }
  }
  return compile_network(std::move(check).grammar_or_throw());
}

void write_output(const std::string& text, const std::string& out_path) {
  if (out_path.empty() || out_path == "-") {
    std::cout << text;
    return;
  }
  write_file(out_path, text);
}

void write_svg(const std::string& dot, const std::string& svg_path) {
  // The file is made here first, so that a folder that is not there or not writable is said as
  // such, not as a failure of Graphviz.
  write_file(svg_path, "");
  const std::string hint =
      "install it (apt-get install graphviz), or use --dot and render it "
      "elsewhere";
  int status = 0;
  try {
    status = run_program_with_input({"dot", "-Tsvg", "-o", svg_path}, dot);
  } catch (const Error& e) {
    std::filesystem::remove(svg_path);
    throw Error(Errc::unsupported, "Graphviz 'dot' is not installed: " + e.message(), {}, hint);
  }
  if (status != 0) {
    std::filesystem::remove(svg_path);
    throw Error(Errc::io_error,
                "Graphviz 'dot' failed (exit status " + std::to_string(status) + ")",
                ErrorPosition::of(svg_path), "its message above says why; --dot prints the input");
  }
}

struct GrammarArgs {
  std::string grammar;
  std::string context;
  bool quiet = false;
};

void add_grammar_file(CLI::App* cmd, GrammarArgs& args) {
  cmd->add_option("grammar", args.grammar, "the .grammar file")->required();
}

void add_check(CLI::App& parent, GlobalOptions& options) {
  auto args = std::make_shared<GrammarArgs>();
  CLI::App* cmd =
      parent.add_subcommand("check", "Parse a grammar and report every error and warning");
  add_grammar_file(cmd, *args);
  cmd->add_flag("--json", options.json, "print the diagnostics as JSON");
  cmd->footer(
      "Example:\n  swh grammar check fixtures/grammars/tutor.grammar\n"
      "Exit code 1 when the grammar has errors.");
  cmd->callback([args, &options] {
    GrammarCheck check = check_grammar(read_file(args->grammar), args->grammar);
    std::size_t errors = check.count(Diagnostic::Severity::error);
    std::size_t warnings = check.count(Diagnostic::Severity::warning);
    options.exit_code = errors > 0 ? 1 : 0;
    std::optional<NetworkCounts> counts;
    if (check.ok()) counts = count_network(compile_network(*check.grammar));
    if (options.json) {
      nlohmann::json out = {{"grammar", args->grammar},
                            {"ok", check.ok()},
                            {"errors", errors},
                            {"warnings", warnings},
                            {"diagnostics", check.diagnostics}};
      if (counts) {
        out["productions"] = check.grammar->productions.size();
        out["nonterminals"] = check.grammar->nonterminals.size();
        out["utterances"] = counts->utterances.to_string();
        out["phrases"] = counts->phrases;
      }
      print_json(out);
      return;
    }
    for (const Diagnostic& d : check.diagnostics) std::cout << d.to_string() << "\n";
    if (counts) {
      std::cout << args->grammar << ": ok: " << check.grammar->productions.size()
                << " productions, " << check.grammar->nonterminals.size() << " nonterminals, "
                << counts->utterances.to_string() << " utterances, " << counts->phrases
                << " phrases" << (warnings ? ", " + std::to_string(warnings) + " warning(s)" : "")
                << "\n";
    } else {
      std::cout << args->grammar << ": " << errors << " error(s), " << warnings << " warning(s)\n";
    }
  });
}

void add_network(CLI::App& parent, GlobalOptions& options) {
  struct Args : GrammarArgs {
    bool dot = false;
    std::string svg;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = parent.add_subcommand("network", "Print the phrasal network: every phrase edge");
  add_grammar_file(cmd, *args);
  cmd->add_flag("--dot", args->dot, "print the network as Graphviz DOT");
  cmd->add_option("--svg", args->svg, "render the network to this SVG file with Graphviz");
  cmd->add_flag("--json", options.json, "print states, edges and conditions as JSON");
  cmd->footer(
      "Examples:\n  swh grammar network tutor.grammar\n"
      "  swh grammar network tutor.grammar --svg tutor.svg\n"
      "  swh grammar network tutor.grammar --dot | dot -Tpng > tutor.png");
  cmd->callback([args, &options] {
    Network network = compile(args->grammar, options.json || args->dot);
    if (!args->svg.empty()) write_svg(network_dot(network), args->svg);
    if (args->dot) {
      std::cout << network_dot(network);
      return;
    }
    if (options.json) {
      nlohmann::json edges = nlohmann::json::array();
      for (const Edge& e : network.edges) edges.push_back(edge_json(network, e));
      nlohmann::json conditions = nlohmann::json::array();
      for (const NetworkCondition& c : network.conditions)
        conditions.push_back({{"text", c.text}, {"line", c.line}});
      print_json({{"grammar", network.source},
                  {"states", network.state_count},
                  {"start", network.start},
                  {"final", network.final},
                  {"edges", edges},
                  {"conditions", conditions}});
      return;
    }
    std::cout << network.state_count << " states, " << network.phrase_count() << " phrases, "
              << network.edges.size() - network.phrase_count() << " empty edge(s)\n";
    std::size_t text_width = 1, functions_width = 1;
    std::vector<std::pair<std::string, std::string>> columns;
    for (const Edge& e : network.edges) {
      std::string functions;
      for (const std::string& f : e.functions) functions += (functions.empty() ? "" : ",") + f;
      columns.push_back({e.empty() ? "ε" : e.text(), functions.empty() ? "-" : functions});
      text_width =
          std::max(text_width, static_cast<std::size_t>(column_after(columns.back().first)));
      functions_width = std::max(functions_width, functions.size());
    }
    auto pad = [](const std::string& text, std::size_t width) {
      return text + std::string(width - static_cast<std::size_t>(column_after(text)) + 1, ' ');
    };
    for (std::size_t i = 0; i < network.edges.size(); ++i) {
      const Edge& e = network.edges[i];
      std::cout << e.id << "  " << std::to_string(e.from) << " -> " << pad(std::to_string(e.to), 3)
                << pad(columns[i].first, text_width)
                << " AS: " << pad(columns[i].second, functions_width)
                << " IF: " << network.condition_text(e) << "\n";
    }
    if (!args->svg.empty()) std::cout << "wrote " << args->svg << "\n";
  });
}

void add_count(CLI::App& parent, GlobalOptions& options) {
  auto args = std::make_shared<GrammarArgs>();
  CLI::App* cmd = parent.add_subcommand("count", "Count utterances, phrases and states (exactly)");
  add_grammar_file(cmd, *args);
  cmd->add_option("--context", args->context,
                  "also count the utterances valid in each context of this JSON file");
  cmd->add_flag("--json", options.json, "print the counts as JSON");
  cmd->footer(
      "Examples:\n  swh grammar count tutor.grammar\n"
      "  swh grammar count tutor.grammar --context contexts.json --json");
  cmd->callback([args, &options] {
    Network network = compile(args->grammar, options.json);
    NetworkCounts counts = count_network(network);
    nlohmann::json per_context = nlohmann::json::array();
    if (!args->context.empty()) {
      Generator generator(network);
      for (const Context& cxt : load_contexts(args->context)) {
        per_context.push_back({{"context", cxt.features()},
                               {"utterances", generator.lattice(cxt).count().to_string()}});
      }
    }
    if (options.json) {
      nlohmann::json out = {
          {"grammar", network.source}, {"utterances", counts.utterances.to_string()},
          {"phrases", counts.phrases}, {"empty_edges", counts.empty_edges},
          {"states", counts.states},   {"distinct_contents", counts.contents}};
      if (!args->context.empty()) out["contexts"] = per_context;
      print_json(out);
      return;
    }
    std::cout << "utterances         " << counts.utterances.to_string() << "\n"
              << "phrases            " << counts.phrases << "\n"
              << "empty edges        " << counts.empty_edges << "\n"
              << "states             " << counts.states << "\n"
              << "distinct contents  " << counts.contents << "\n";
    for (const nlohmann::json& c : per_context) {
      std::cout << "in " << json_text(c["context"]) << ": " << c["utterances"].get<std::string>()
                << "\n";
    }
  });
}

void add_script(CLI::App& parent, GlobalOptions& options) {
  struct Args : GrammarArgs {
    ScriptOptions script;
    std::string format = "text";
    std::string out;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = parent.add_subcommand(
      "script", "Write the performer's script: the fewest lines that record every phrase");
  add_grammar_file(cmd, *args);
  cmd->add_option("--renditions,-k", args->script.renditions, "recordings wanted of every phrase")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--seed", args->script.seed, "another seed gives another script of the same size")
      ->capture_default_str();
  cmd->add_option("--format", args->format, "text (for the performer), json or csv (the unit spec)")
      ->capture_default_str()
      ->check(CLI::IsMember({"text", "json", "csv"}));
  cmd->add_flag("--json", options.json, "the same as --format json");
  cmd->add_option("--out,-o", args->out, "write to this file instead of standard output");
  cmd->footer(
      "Examples:\n  swh grammar script fixtures/grammars/tutor.grammar\n"
      "  swh grammar script tutor.grammar --renditions 3 --seed 7\n"
      "  swh grammar script tutor.grammar --format csv -o unit-spec.csv");
  cmd->callback([args, &options] {
    Network network = compile(args->grammar, options.json || args->format != "text");
    Script script = write_script(network, args->script);
    std::string format = options.json ? "json" : args->format;
    write_output(format == "json"  ? script_json(network, script)
                 : format == "csv" ? script_csv(network, script)
                                   : script_text(network, script),
                 args->out);
  });
}

void add_generate(CLI::App& parent, GlobalOptions& options) {
  struct Args : GrammarArgs {
    std::size_t limit = 20;
    std::size_t sample = 0;
    std::uint64_t seed = 1;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = parent.add_subcommand(
      "generate", "List (or sample) the utterances valid in an application context");
  add_grammar_file(cmd, *args);
  cmd->add_option("--context,-c", args->context,
                  "JSON file: one context object, an array of them, or JSON Lines")
      ->required();
  cmd->add_option("--limit", args->limit, "list at most this many utterances per context")
      ->capture_default_str();
  cmd->add_option("--sample", args->sample,
                  "draw this many utterances uniformly at random instead");
  cmd->add_option("--seed", args->seed, "seed of --sample")->capture_default_str();
  cmd->add_flag("--json", options.json, "print the results as JSON");
  cmd->footer(
      "Examples:\n  swh grammar generate tutor.grammar --context early-grab.json\n"
      "  swh grammar generate tutor.grammar -c contexts.json --sample 3 --seed 9 --json\n"
      "Exit code 1 when some context admits no utterance; the closest ones and the\n"
      "conditions they fail are printed.");
  cmd->callback([args, &options] {
    Network network = compile(args->grammar, options.json);
    Generator generator(network);
    std::mt19937_64 rng(args->seed);
    nlohmann::json results = nlohmann::json::array();
    for (const Context& cxt : load_contexts(args->context)) {
      Lattice lattice = generator.lattice(cxt);
      nlohmann::json result = {{"context", cxt.features()}, {"count", lattice.count().to_string()}};
      nlohmann::json utterances = nlohmann::json::array();
      if (args->sample > 0 && !lattice.empty()) {
        for (std::size_t i = 0; i < args->sample; ++i)
          utterances.push_back(path_json(network, lattice.sample(rng)));
      } else {
        lattice.for_each(args->limit, [&](const Path& path) {
          utterances.push_back(path_json(network, path));
          return true;
        });
      }
      result["utterances"] = utterances;
      if (lattice.empty()) {
        options.exit_code = 1;
        nlohmann::json closest = nlohmann::json::array();
        for (const ClosePath& close : lattice.explain()) {
          nlohmann::json failed = nlohmann::json::array();
          for (int c : close.failed_conditions) failed.push_back(failure_json(network, cxt, c));
          nlohmann::json entry = path_json(network, close.edges);
          entry["failed"] = failed;
          closest.push_back(entry);
        }
        result["closest"] = closest;
      }
      results.push_back(result);
    }
    if (options.json) {
      print_json(results.size() == 1 ? results[0] : results);
      return;
    }
    for (const nlohmann::json& r : results) {
      std::cout << "context " << json_text(r["context"]) << ": " << r["count"].get<std::string>()
                << " utterance(s)\n";
      for (const nlohmann::json& u : r["utterances"])
        std::cout << "  " << u["text"].get<std::string>() << "\n";
      if (!r.contains("closest")) continue;
      std::cout << "  none is valid; the closest, with the conditions they fail:\n";
      for (const nlohmann::json& c : r["closest"]) {
        std::cout << "  - " << c["text"].get<std::string>() << "\n";
        for (const nlohmann::json& f : c["failed"]) {
          std::string values;
          for (const auto& [name, value] : f["features"].items()) {
            values += (values.empty() ? "" : ", ") + name + " is " + value.get<std::string>();
          }
          std::cout << "      fails " << f["condition"].get<std::string>() << " (line "
                    << f["line"].get<int>() << ")" << (values.empty() ? "" : ": " + values) << "\n";
        }
      }
    }
  });
}

}  // namespace

void add_grammar_command(CLI::App& app, GlobalOptions& options) {
  CLI::App* grammar = app.add_subcommand(
      "grammar", "Character grammars: check, network, count, performer's script, generation");
  grammar->require_subcommand(1);
  grammar->footer(
      "Examples:\n  swh grammar check fixtures/grammars/tutor.grammar\n"
      "  swh grammar script fixtures/grammars/tutor.grammar --renditions 2\n"
      "The format is described in docs/grammar.md.");
  add_check(*grammar, options);
  add_network(*grammar, options);
  add_count(*grammar, options);
  add_script(*grammar, options);
  add_generate(*grammar, options);
}

}  // namespace swh::cli
