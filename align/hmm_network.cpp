// The forced-alignment network: words with their pronunciations, cross-word triphones, optional
// pauses.
#include "align/hmm_network.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "swh/error.hpp"

namespace swh::align {
namespace {

// A word's copies of one pronunciation: its entries by the left context they were made for,
// its exits by the right context. A one-phone word has a copy for each pair of contexts, which
// is the entry for its left and the exit for its right.
struct WordCopies {
  int first_phone = 0, last_phone = 0;
  std::map<int, int> entry_by_left, exit_by_right;
  struct OnePhone {
    int left, right, node;
  };
  std::vector<OnePhone> one_phone;
};

class Builder {
 public:
  explicit Builder(const AcousticModel& model) : model_(model) {}

  int add(int phone, int word, int variant, int position, HmmNodeKind kind = HmmNodeKind::word) {
    HmmNode n;
    n.kind = kind;
    n.phone = phone;
    n.word = word;
    n.variant = variant;
    n.position = position;
    network.nodes.push_back(std::move(n));
    return static_cast<int>(network.nodes.size()) - 1;
  }
  void arc(int from, int to, double log_weight) {
    network.nodes[static_cast<std::size_t>(from)].next.push_back(
        {to, static_cast<float>(log_weight)});
  }
  int triphone(int base, int left, int right, char position) const {
    return model_.phone(model_.ci_phones[static_cast<std::size_t>(base)],
                        model_.ci_phones[static_cast<std::size_t>(left)],
                        model_.ci_phones[static_cast<std::size_t>(right)], position);
  }

  // One pronunciation of word `word`, with a copy of its first phone for every left context and
  // of its last for every right context (both, for a one-phone word).
  WordCopies add_word(int word, int variant, const std::vector<int>& phones,
                      const std::vector<int>& lefts, const std::vector<int>& rights) {
    WordCopies w;
    w.first_phone = phones.front();
    w.last_phone = phones.back();
    const std::size_t n = phones.size();
    if (n == 1) {
      for (const int l : lefts)
        for (const int r : rights)
          w.one_phone.push_back({l, r, add(triphone(phones[0], l, r, 's'), word, variant, 0)});
      return w;
    }
    std::vector<int> middle;
    for (std::size_t j = 1; j + 1 < n; ++j)
      middle.push_back(add(triphone(phones[j], phones[j - 1], phones[j + 1], 'i'), word, variant,
                           static_cast<int>(j)));
    for (std::size_t j = 1; j < middle.size(); ++j) arc(middle[j - 1], middle[j], 0);
    for (const int r : rights)
      w.exit_by_right[r] = add(triphone(phones[n - 1], phones[n - 2], r, 'e'), word, variant,
                               static_cast<int>(n - 1));
    for (const int l : lefts) {
      const int entry = add(triphone(phones[0], l, phones[1], 'b'), word, variant, 0);
      w.entry_by_left[l] = entry;
      if (!middle.empty()) {
        arc(entry, middle.front(), 0);
      } else {
        for (const auto& [r, exit] : w.exit_by_right) arc(entry, exit, 0);
      }
    }
    if (!middle.empty())
      for (const auto& [r, exit] : w.exit_by_right) arc(middle.back(), exit, 0);
    return w;
  }

  HmmNetwork network;

 private:
  const AcousticModel& model_;
};

// The model's speech phones (not its fillers), as CI phone ids.
std::vector<int> speech_phones(const AcousticModel& model) {
  std::vector<int> out;
  for (std::size_t p = 0; p < model.ci_phones.size(); ++p)
    if (!model.phones[p].filler) out.push_back(static_cast<int>(p));
  return out;
}

// A loop of `phones`, every one followed by any, each entered with `phone_log`: its nodes.
std::vector<int> add_phone_loop(Builder& b, const std::vector<int>& phones, int word,
                                HmmNodeKind kind, double phone_log) {
  std::vector<int> loop;
  for (const int p : phones) loop.push_back(b.add(p, word, 0, 0, kind));
  for (const int g : loop)
    for (const int h : loop) b.arc(g, h, phone_log);
  return loop;
}

}  // namespace

HmmNetwork phone_loop_network(const AcousticModel& model, double phone_log) {
  Builder b(model);
  std::vector<int> phones = speech_phones(model);
  phones.push_back(model.silence);
  for (const int n : add_phone_loop(b, phones, 0, HmmNodeKind::inserted, phone_log)) {
    b.network.starts.push_back({n, static_cast<float>(phone_log)});
    b.network.ends.push_back({n, 0});
  }
  return std::move(b.network);
}

HmmNetwork forced_network(const AcousticModel& model,
                          const std::vector<std::vector<std::vector<std::string>>>& words,
                          const ForcedNetworkOptions& options) {
  if (words.empty()) throw Error(Errc::invalid_argument, "there are no words to align");
  const int silence = model.silence;
  // Each word's pronunciations as CI phone ids.
  std::vector<std::vector<std::vector<int>>> phones(words.size());
  for (std::size_t i = 0; i < words.size(); ++i) {
    if (words[i].empty())
      throw Error(Errc::invalid_argument,
                  "word " + std::to_string(i + 1) + " has no pronunciation");
    for (const std::vector<std::string>& pronunciation : words[i]) {
      std::vector<int> ids;
      for (const std::string& p : pronunciation) {
        const int id = model.ci_phone(p);
        if (id < 0 || model.phones[static_cast<std::size_t>(id)].filler)
          throw Error(Errc::invalid_argument, "word " + std::to_string(i + 1) +
                                                  " has the phone \"" + p +
                                                  "\", which the acoustic model lacks");
        ids.push_back(id);
      }
      if (ids.empty())
        throw Error(Errc::invalid_argument,
                    "word " + std::to_string(i + 1) + " has an empty pronunciation");
      phones[i].push_back(std::move(ids));
    }
  }
  const double pause = std::log(options.pause_probability),
               no_pause = std::log1p(-options.pause_probability);

  Builder b(model);
  // The contexts a word's edges can meet: the neighbours' edge phones, and a pause.
  const auto edge_phones = [&](std::size_t i, bool last) {
    std::vector<int> out = {silence};
    for (const std::vector<int>& p : phones[i]) out.push_back(last ? p.back() : p.front());
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  };
  std::vector<std::vector<WordCopies>> slots(words.size());
  for (std::size_t i = 0; i < words.size(); ++i) {
    const std::vector<int> lefts = i == 0 ? std::vector<int>{silence} : edge_phones(i - 1, true);
    const std::vector<int> rights =
        i + 1 == words.size() ? std::vector<int>{silence} : edge_phones(i + 1, false);
    for (std::size_t v = 0; v < phones[i].size(); ++v)
      slots[i].push_back(
          b.add_word(static_cast<int>(i), static_cast<int>(v), phones[i][v], lefts, rights));
  }
  // The ways into word i made for left context `context` (`into`), or out of it made for right
  // context `context`, of the pronunciations whose first (last) phone is `edge` (-1: any).
  const auto copies = [&](std::size_t i, bool into, int context, int edge) {
    std::vector<int> out;
    for (const WordCopies& w : slots[i]) {
      if (edge >= 0 && (into ? w.first_phone : w.last_phone) != edge) continue;
      const std::map<int, int>& by_context = into ? w.entry_by_left : w.exit_by_right;
      if (const auto e = by_context.find(context); e != by_context.end()) out.push_back(e->second);
      for (const WordCopies::OnePhone& c : w.one_phone)
        if ((into ? c.left : c.right) == context) out.push_back(c.node);
    }
    return out;
  };
  const auto entries = [&](std::size_t i, int left, int first) {
    return copies(i, true, left, first);
  };
  const auto exits = [&](std::size_t i, int right, int last) {
    return copies(i, false, right, last);
  };

  // At junction j (before word j; j = n after the last): where a path arrives with a pause
  // for context (the start, or word j − 1 ended for a pause), and where it leaves so.
  const std::size_t n = words.size();
  constexpr int kStart = -1, kEnd = -1;
  const auto sources = [&](std::size_t j) {
    return j == 0 ? std::vector<int>{kStart} : exits(j - 1, silence, -1);
  };
  const auto targets = [&](std::size_t j) {
    return j == n ? std::vector<int>{kEnd} : entries(j, silence, -1);
  };
  const auto link = [&](int from, int to, double log_weight) {
    if (from == kStart && to == kEnd) return;
    if (from == kStart) {
      b.network.starts.push_back({to, static_cast<float>(log_weight)});
    } else if (to == kEnd) {
      b.network.ends.push_back({from, static_cast<float>(log_weight)});
    } else {
      b.arc(from, to, log_weight);
    }
  };
  // A pause (optional) at every junction, and the words straight on where there is none: the
  // exit made for the next word's first phone into the entry made for this word's last.
  std::vector<int> gaps;
  for (std::size_t j = 0; j <= n; ++j) {
    const int gap = b.add(silence, static_cast<int>(j), 0, 0, HmmNodeKind::pause);
    gaps.push_back(gap);
    for (const int from : sources(j)) link(from, gap, pause);
    for (const int to : targets(j)) link(gap, to, 0);
    if (j == 0 || j == n) {
      for (const int from : sources(j))
        for (const int to : targets(j)) link(from, to, no_pause);
      continue;
    }
    for (const std::vector<int>& before : phones[j - 1])
      for (const std::vector<int>& after : phones[j])
        for (const int x : exits(j - 1, after.front(), before.back()))
          for (const int e : entries(j, before.back(), after.front())) b.arc(x, e, no_pause);
  }
  if (options.misreads) {
    const MisreadWeights& weight = *options.misreads;
    // A loop of the model's speech phones, context-independent: what the speaker said instead
    // of a word, or besides the words.
    const std::vector<int> loop_phones = speech_phones(model);
    const auto add_loop = [&](int word, HmmNodeKind kind, const std::vector<int>& from,
                              double entry_log, const std::vector<int>& to) {
      for (const int g : add_phone_loop(b, loop_phones, word, kind, weight.phone_log)) {
        b.network.nodes[static_cast<std::size_t>(g)].frame_log =
            static_cast<float>(options.loop_frame_log);
        for (const int f : from) link(f, g, entry_log + weight.phone_log);
        for (const int t : to) link(g, t, 0);
      }
    };
    for (std::size_t j = 0; j <= n; ++j) {
      std::vector<int> from = sources(j), after = targets(j);
      from.push_back(gaps[j]);
      after.push_back(gaps[j]);
      add_loop(static_cast<int>(j), HmmNodeKind::inserted, from,
               j == 0 || j == n ? weight.edge_insertion_log : weight.insertion_log, after);
      if (j == n) continue;
      std::vector<int> next = targets(j + 1);
      next.push_back(gaps[j + 1]);
      add_loop(static_cast<int>(j), HmmNodeKind::substituted, from, weight.substitution_log, next);
      // A word not said: from before it straight to after it.
      for (const int f : from)
        for (const int t : next) link(f, t, weight.deletion_log);
    }
  }
  // Arcs found twice (two pronunciations sharing edge phones) are kept once.
  for (HmmNode& node : b.network.nodes) {
    std::sort(node.next.begin(), node.next.end(), [](const HmmArc& x, const HmmArc& y) {
      return x.to < y.to || (x.to == y.to && x.log_weight > y.log_weight);
    });
    node.next.erase(std::unique(node.next.begin(), node.next.end(),
                                [](const HmmArc& x, const HmmArc& y) { return x.to == y.to; }),
                    node.next.end());
  }
  return std::move(b.network);
}

}  // namespace swh::align
