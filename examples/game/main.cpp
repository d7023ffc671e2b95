// The smallest game: it opens a character's unit database, asks it to speak for a context and
// writes what it got (the reply's WAV, BVH and timeline), printing the phrases as it would
// schedule them. Exit codes: 0 spoken, 1 swh refused (the message says why), 2 usage.
#include <cstdio>
#include <string>

#include <swh/character.hpp>

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr,
                 "usage: tutor_game UNITS.sqlite CONTEXT_JSON OUT_STEM\n"
                 "example: tutor_game units.sqlite '{\"type\": \"action-error\"}' out/reply\n");
    return 2;
  }
  try {
    const swh::Character character = swh::Character::open(argv[1]);
    swh::SayOptions options;
    options.selection = swh::Selection::sample;
    options.seed = 7;
    const swh::Utterance reply = character.say(argv[2], options);
    reply.write(argv[3]);
    std::printf("swh %s (headers %s), %s\n", swh::version(), SWH_VERSION_STRING,
                character.grammar().c_str());
    std::printf("%.2f s of speech at %d Hz, motion at %.0f fps, %zu phrases\n",
                reply.timeline.duration_s, reply.sample_rate, reply.timeline.frame_rate,
                reply.timeline.phrases.size());
    for (const swh::TimelinePhrase& phrase : reply.timeline.phrases) {
      std::printf("  %6.2f s  %-30s stroke %s\n", phrase.start_s, phrase.text.c_str(),
                  phrase.gesture.stroke ? std::to_string(*phrase.gesture.stroke).c_str() : "none");
    }
    return 0;
  } catch (const swh::Error& e) {
    std::fprintf(stderr, "tutor_game: %s\n", e.what());
    return 1;
  }
}
