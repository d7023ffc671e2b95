// The studio's server over real HTTP on this machine's loopback addresses, against a store
// with a proposed simulated session: what it serves and to whom (the token on any address but
// 127.0.0.1, the token's header for every change, nothing of another session), and the
// decisions it takes — checked field by field, stored as changes under the analyst's name,
// a decision on an old version kept as a conflict.
#include "studio/studio_server.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <thread>

#include <nlohmann/json.hpp>

#include "align/aligner.hpp"
#include "align/session_alignment.hpp"
#include "ingest/take_ingest.hpp"
#include "review/agreement.hpp"
#include "review/session_proposals.hpp"
#include "review/take_analysis.hpp"
#include "store/session.hpp"
#include "support/proposed_session.hpp"
#include "support/simulated_session.hpp"
#include "support/temp_folder.hpp"

// Last: it includes <resolv.h>, whose _res macro breaks Eigen's headers included after it.
#include <httplib.h>

namespace swh::studio {
namespace {

class Studio : public swh::testing::TempFolderTest {
 protected:
  void SetUp() override {
    swh::testing::TempFolderTest::SetUp();
    if (!swh::testing::skeleton_available()) GTEST_SKIP() << "assimp-testmodels is absent: skipped";
    store_.emplace(swh::testing::proposed_tutor_store(path("store"), {"S01_L001_T01"}));
  }
  void TearDown() override {
    if (server_) {
      server_->stop();
      serving_.join();
    }
    swh::testing::TempFolderTest::TearDown();
  }
  // The studio on `bind`, serving on a thread of its own; returns a client for it.
  httplib::Client start(const std::string& bind) {
    server_ = std::make_unique<StudioServer>(*store_, StudioOptions{"day1", bind, 0, "", ""});
    const int port = server_->bind();
    serving_ = std::thread([this] { server_->run(); });
    httplib::Client client(bind, port);
    client.set_connection_timeout(5);
    client.set_read_timeout(30);
    return client;
  }
  std::vector<store::AnnotationState> items() {
    const store::TakeRecord take =
        store::require_take(store_->catalog(), store::require_session(*store_, "day1"), "L001_T01");
    return store_->catalog().annotations().of_take(take.id);
  }
  std::optional<store::Store> store_;
  std::unique_ptr<StudioServer> server_;
  std::thread serving_;
};

nlohmann::json json_of(const httplib::Result& r) {
  EXPECT_TRUE(r) << "no answer";
  return r ? nlohmann::json::parse(r->body) : nlohmann::json();
}

TEST_F(Studio, OnTheLoopbackItServesAndTakesTokenedDecisions) {
  httplib::Client client = start("127.0.0.1");
  const httplib::Result session = client.Get("/api/session");
  ASSERT_TRUE(session);
  EXPECT_EQ(session->status, 200);
  EXPECT_EQ(json_of(session)["session"]["session"]["name"], "day1") << session->body;

  const httplib::Result take = client.Get("/api/take/L001_T01");
  ASSERT_TRUE(take);
  ASSERT_EQ(take->status, 200) << take->body;
  const nlohmann::json view = json_of(take);
  const double duration = view["duration_s"].get<double>();
  EXPECT_GT(duration, 1);
  EXPECT_NEAR(static_cast<double>(view["waveform"]["max"].size()) /
                  view["waveform"]["buckets_per_s"].get<double>(),
              duration, 0.01);
  EXPECT_FALSE(view["phrases"].empty());
  EXPECT_FALSE(view["effort"]["hands"].empty());
  EXPECT_TRUE(view["media"].contains("skeleton"));
  std::vector<nlohmann::json> accents;
  for (const nlohmann::json& item : view["items"])
    if (item["kind"] == "pitch_accent") accents.push_back(item);
  ASSERT_GE(accents.size(), 2u) << "the take has accent proposals";
  const nlohmann::json accent = accents[0];

  const nlohmann::json move = {{"analyst", "ana"},
                               {"key", accent["key"]},
                               {"version", accent["version"]},
                               {"action", "moved"},
                               {"time_s", accent["time_s"].get<double>() + 0.005}};
  // No token header: refused, and nothing stored.
  const httplib::Result bare =
      client.Post("/api/take/L001_T01/decisions", move.dump(), "application/json");
  ASSERT_TRUE(bare);
  EXPECT_EQ(bare->status, 401);
  const httplib::Headers tokened = {{"X-Swh-Token", server_->token()}};
  const httplib::Result forged = client.Post(
      "/api/take/L001_T01/decisions", {{"X-Swh-Token", "0123"}}, move.dump(), "application/json");
  ASSERT_TRUE(forged);
  EXPECT_EQ(forged->status, 401);
  for (const store::AnnotationState& s : items()) EXPECT_FALSE(s.state.has_value());

  const std::string before = server_->version();
  const httplib::Result stored =
      client.Post("/api/take/L001_T01/decisions", tokened, move.dump(), "application/json");
  ASSERT_TRUE(stored);
  ASSERT_EQ(stored->status, 200) << stored->body;
  const nlohmann::json item = json_of(stored)["item"];
  EXPECT_EQ(item["state"], "moved");
  EXPECT_EQ(item["analyst"], "ana");
  EXPECT_EQ(item["version"], 1);
  EXPECT_FALSE(item["conflict"].get<bool>());
  EXPECT_NE(server_->version(), before);

  // Ben decides on the version Ana changed meanwhile: kept, as a conflict.
  nlohmann::json late = move;
  late["analyst"] = "ben";
  late["action"] = "rejected";
  const httplib::Result conflicting =
      client.Post("/api/take/L001_T01/decisions", tokened, late.dump(), "application/json");
  ASSERT_TRUE(conflicting);
  EXPECT_EQ(json_of(conflicting)["item"]["conflict"], true) << conflicting->body;
  // Both changes, for the page to show them side by side.
  const std::string key = accent["key"];
  const nlohmann::json history =
      json_of(client.Get(("/api/take/L001_T01/items/" + key + "/changes").c_str()));
  ASSERT_EQ(history["changes"].size(), 2u) << history.dump();
  EXPECT_EQ(history["changes"][0]["analyst"], "ana");
  EXPECT_EQ(history["changes"][1]["analyst"], "ben");
  EXPECT_EQ(history["changes"][1]["base_version"], 0);
  EXPECT_TRUE(history["changes"][1]["conflict"].get<bool>());
  const nlohmann::json overview = json_of(client.Get("/api/session"));
  ASSERT_EQ(overview["review"]["takes"].size(), 1u) << overview.dump();
  EXPECT_EQ(overview["review"]["takes"][0]["conflicts"].size(), 1u);
  EXPECT_EQ(overview["review"]["analysts"]["ben"], 1);

  // A class for the first phrase, a point added by hand.
  const httplib::Result classified = client.Post("/api/take/L001_T01/decisions", tokened,
                                                 nlohmann::json{{"analyst", "ana"},
                                                                {"action", "classified"},
                                                                {"kind", "gesture_class"},
                                                                {"phrase", 0},
                                                                {"label", "e"}}
                                                     .dump(),
                                                 "application/json");
  ASSERT_TRUE(classified);
  EXPECT_EQ(json_of(classified)["item"]["label"], "expressive") << classified->body;
  const httplib::Result added = client.Post("/api/take/L001_T01/decisions", tokened,
                                            nlohmann::json{{"analyst", "ana"},
                                                           {"action", "added"},
                                                           {"kind", "pitch_accent"},
                                                           {"phrase", 0},
                                                           {"time_s", 0.5}}
                                                .dump(),
                                            "application/json");
  ASSERT_TRUE(added);
  EXPECT_EQ(json_of(added)["item"]["state"], "added") << added->body;

  // An undo is a change too: the second accent confirmed and taken back is as proposed again,
  // at version 2; the point added by hand, undone, is rejected.
  const auto post = [&](const nlohmann::json& body) {
    const httplib::Result r =
        client.Post("/api/take/L001_T01/decisions", tokened, body.dump(), "application/json");
    EXPECT_TRUE(r && r->status == 200) << (r ? r->body : "no answer");
    return r ? json_of(r)["item"] : nlohmann::json();
  };
  const nlohmann::json confirmed = post({{"analyst", "ana"},
                                         {"key", accents[1]["key"]},
                                         {"version", 0},
                                         {"action", "confirmed"},
                                         {"time_s", accents[1]["time_s"]}});
  EXPECT_EQ(confirmed["state"], "confirmed");
  const nlohmann::json reverted =
      post({{"analyst", "ana"}, {"key", accents[1]["key"]}, {"version", 1}, {"action", "undone"}});
  EXPECT_EQ(reverted["state"], "proposed");
  EXPECT_EQ(reverted["version"], 2);
  EXPECT_DOUBLE_EQ(reverted["time_s"].get<double>(), accents[1]["time_s"].get<double>());
  const nlohmann::json removed = post({{"analyst", "ana"},
                                       {"key", json_of(added)["item"]["key"]},
                                       {"version", 1},
                                       {"action", "undone"}});
  EXPECT_EQ(removed["state"], "rejected");

  std::size_t changed = 0;
  for (const store::AnnotationState& s : items()) changed += s.state.has_value();
  EXPECT_EQ(changed, 3u) << "the first accent, the class, the added point (rejected)";
  std::size_t stored_changes = 0;
  for (const store::AnnotationState& s : items())
    if (s.item.id) stored_changes += store_->catalog().annotations().changes(s.item.id).size();
  EXPECT_EQ(stored_changes, 7u) << "move, conflicting reject, class, add, confirm, two undos";
}

struct Refused {
  const char* name;
  nlohmann::json change;  // over a valid move of the first accent
  const char* says;
};

TEST_F(Studio, EveryValueFromTheBrowserIsCheckedAndARefusalStoresNothing) {
  httplib::Client client = start("127.0.0.1");
  const nlohmann::json view = json_of(client.Get("/api/take/L001_T01"));
  nlohmann::json accent;
  for (const nlohmann::json& item : view["items"])
    if (item["kind"] == "pitch_accent" && accent.is_null()) accent = item;
  ASSERT_FALSE(accent.is_null());
  const nlohmann::json valid = {{"analyst", "ana"},
                                {"key", accent["key"]},
                                {"version", 0},
                                {"action", "moved"},
                                {"time_s", 0.5}};
  const std::vector<Refused> rows = {
      {"no analyst", {{"analyst", ""}}, "analyst is missing"},
      {"control character", {{"analyst", "a\nb"}}, "control character"},
      {"unknown item", {{"key", "p999999"}}, "not an item of take L001_T01"},
      {"not a key", {{"key", "../etc"}}, "names no item"},
      {"version ahead", {{"version", 7}}, "is not one"},
      {"time past the end", {{"time_s", view["duration_s"].get<double>() + 1}}, "outside the take"},
      {"negative time", {{"time_s", -0.1}}, "outside the take"},
      {"time not a number", {{"time_s", "soon"}}, "not a number"},
      {"unknown action", {{"action", "deleted"}}, "deleted"},
      {"class on a point", {{"action", "classified"}}, "cannot change a pitch_accent"},
  };
  const httplib::Headers tokened = {{"X-Swh-Token", server_->token()}};
  for (const Refused& row : rows) {
    nlohmann::json body = valid;
    body.update(row.change);
    const httplib::Result r =
        client.Post("/api/take/L001_T01/decisions", tokened, body.dump(), "application/json");
    ASSERT_TRUE(r) << row.name;
    EXPECT_EQ(r->status, 400) << row.name << ": " << r->body;
    EXPECT_NE(r->body.find(row.says), std::string::npos) << row.name << ": " << r->body;
  }
  const httplib::Result not_json =
      client.Post("/api/take/L001_T01/decisions", tokened, "{\"analyst\":", "application/json");
  ASSERT_TRUE(not_json);
  EXPECT_EQ(not_json->status, 400);
  const httplib::Result no_take =
      client.Post("/api/take/L009_T09/decisions", tokened, valid.dump(), "application/json");
  ASSERT_TRUE(no_take);
  EXPECT_EQ(no_take->status, 404);
  for (const store::AnnotationState& s : items()) EXPECT_FALSE(s.state.has_value());
}

TEST_F(Studio, AnyOtherAddressNeedsTheTokenAndNothingOutsideTheSessionIsServed) {
  // Another session in the same store, with a take of its own.
  store::SessionSpec spec;
  spec.name = "day2";
  spec.grammar = SWH_PROJECT_FIXTURES "/grammars/tutor.grammar";
  spec.mocap_origin = "00:00:00:00";
  store::create_session(*store_, spec);
  ingest::IngestRequest other;
  other.session = "day2";
  other.paths = {swh::testing::simulated_session() + "/S01_L002_T01"};
  ingest::ingest_take(*store_, other);
  const store::TakeRecord theirs =
      store::require_take(store_->catalog(), store::require_session(*store_, "day2"), "L002_T01");
  const std::string their_audio = store_->catalog().streams().of_take(theirs.id).front().sha256;

  httplib::Client client = start("127.0.0.2");
  for (const char* path :
       {"/api/session", "/api/take/L001_T01", "/api/version", "/api/take/L001_T01/items"}) {
    const httplib::Result r = client.Get(path);
    ASSERT_TRUE(r) << path;
    EXPECT_EQ(r->status, 401) << path;
  }
  const httplib::Result by_link = client.Get(("/api/session?token=" + server_->token()).c_str());
  ASSERT_TRUE(by_link);
  EXPECT_EQ(by_link->status, 200);
  const std::string cookie = by_link->get_header_value("Set-Cookie");
  EXPECT_NE(cookie.find("HttpOnly"), std::string::npos) << cookie;
  const httplib::Result by_cookie =
      client.Get("/api/version", {{"Cookie", cookie.substr(0, cookie.find(';'))}});
  ASSERT_TRUE(by_cookie);
  EXPECT_EQ(by_cookie->status, 200);

  // The take's audio is the session's; the catalog file, another session's object, a path
  // outside the store are not.
  const httplib::Headers tokened = {{"X-Swh-Token", server_->token()}};
  const nlohmann::json view = json_of(client.Get("/api/take/L001_T01", tokened));
  const std::string audio = view["media"]["audio"]["sha256"];
  const httplib::Result medium = client.Get(("/media/" + audio).c_str(), tokened);
  ASSERT_TRUE(medium);
  EXPECT_EQ(medium->status, 200);
  EXPECT_EQ(medium->get_header_value("Content-Type"), "audio/wav");
  EXPECT_EQ(medium->body.substr(0, 4), "RIFF");
  const httplib::Result part = client.Get(
      ("/media/" + audio).c_str(), {{"X-Swh-Token", server_->token()}, {"Range", "bytes=0-3"}});
  ASSERT_TRUE(part);
  EXPECT_EQ(part->status, 206);
  EXPECT_EQ(part->body, "RIFF");
  for (const std::string& path : {"/media/" + their_audio, "/media/" + std::string(64, '0'),
                                  std::string("/media/../catalog.sqlite"),
                                  std::string("/catalog.sqlite"), std::string("/../store")}) {
    const httplib::Result r = client.Get(path.c_str(), tokened);
    ASSERT_TRUE(r) << path;
    EXPECT_EQ(r->status, 404) << path;
  }
}

// The take's video as the page plays it, made once and kept; agreement as `swh review agreement
// --json` prints it, its parameters checked.
TEST_F(Studio, TheVideoAsABrowserPlaysItAndTheAnalystsAgreement) {
  httplib::Client client = start("127.0.0.1");
  const nlohmann::json view = json_of(client.Get("/api/take/L001_T01"));
  ASSERT_TRUE(view["media"].contains("video")) << view["media"].dump();
  const std::string browser = view["media"]["video"]["browser"];
  const httplib::Result copy = client.Get(browser.c_str());
  ASSERT_TRUE(copy);
  ASSERT_EQ(copy->status, 200) << copy->body;
  EXPECT_EQ(copy->get_header_value("Content-Type"), "video/webm");
  EXPECT_EQ(copy->body.substr(0, 4), "\x1a\x45\xdf\xa3") << "an EBML (WebM) file";
  const std::string cached = store_->root() + "/cache/browser/" +
                             view["media"]["video"]["sha256"].get<std::string>() + ".webm";
  ASSERT_TRUE(std::filesystem::exists(cached));
  const auto made = std::filesystem::last_write_time(cached);
  const httplib::Result again = client.Get(browser.c_str(), {{"Range", "bytes=0-3"}});
  ASSERT_TRUE(again);
  EXPECT_EQ(again->status, 206);
  EXPECT_EQ(std::filesystem::last_write_time(cached), made) << "made once";
  // The speech alone, mono 16-bit, every sample the analysis has.
  const httplib::Result speech =
      client.Get(view["media"]["audio"]["speech"].get<std::string>().c_str());
  ASSERT_TRUE(speech);
  ASSERT_EQ(speech->status, 200) << speech->body;
  EXPECT_EQ(speech->body.substr(0, 4), "RIFF");
  const auto u16 = [&](std::size_t at) {
    return static_cast<unsigned>(static_cast<unsigned char>(speech->body[at])) |
           static_cast<unsigned>(static_cast<unsigned char>(speech->body[at + 1])) << 8;
  };
  EXPECT_EQ(u16(22), 1u) << "one channel";
  EXPECT_EQ(u16(34), 16u) << "16 bits";
  const review::TakeSound sound = review::read_take_sound(
      *store_,
      store::require_take(store_->catalog(), store::require_session(*store_, "day1"), "L001_T01"));
  EXPECT_EQ(speech->body.size(), 44 + 2 * sound.speech.size());
  EXPECT_EQ(u16(24) | u16(26) << 16, static_cast<unsigned>(sound.sample_rate));

  const std::string audio = view["media"]["audio"]["sha256"];
  const httplib::Result not_video = client.Get(("/media/" + audio + "/browser.webm").c_str());
  ASSERT_TRUE(not_video);
  EXPECT_EQ(not_video->status, 404) << "the sound has no picture";

  const httplib::Headers tokened = {{"X-Swh-Token", server_->token()}};
  nlohmann::json accent;
  for (const nlohmann::json& item : view["items"])
    if (item["kind"] == "pitch_accent" && accent.is_null()) accent = item;
  ASSERT_FALSE(accent.is_null());
  for (const char* analyst : {"ana", "ben"}) {
    const httplib::Result r =
        client.Post("/api/take/L001_T01/decisions", tokened,
                    nlohmann::json{{"analyst", analyst},
                                   {"key", accent["key"]},
                                   {"version", std::string(analyst) == "ana" ? 0 : 1},
                                   {"action", "moved"},
                                   {"time_s", accent["time_s"].get<double>() +
                                                  (std::string(analyst) == "ana" ? 0.0 : 0.080)}}
                        .dump(),
                    "application/json");
    ASSERT_TRUE(r && r->status == 200) << (r ? r->body : "no answer");
  }
  const nlohmann::json agreement = json_of(client.Get("/api/agreement?analysts=ana,ben"));
  nlohmann::json expected = review::review_agreement(*store_, "day1", "ana", "ben");
  EXPECT_EQ(agreement, expected);
  EXPECT_EQ(agreement["disagreements"].size(), 1u) << agreement.dump();
  EXPECT_EQ(json_of(client.Get("/api/agreement?analysts=ana,ben&tolerance_ms=100")),
            nlohmann::json(review::review_agreement(*store_, "day1", "ana", "ben", 0.1)));
  for (const char* bad :
       {"/api/agreement", "/api/agreement?analysts=ana", "/api/agreement?analysts=ana,ben,cleo",
        "/api/agreement?analysts=ana,ana", "/api/agreement?analysts=ana,ben&tolerance_ms=abc",
        "/api/agreement?analysts=ana,ben&tolerance_ms=5000"}) {
    const httplib::Result r = client.Get(bad);
    ASSERT_TRUE(r) << bad;
    EXPECT_EQ(r->status, 400) << bad << ": " << r->body;
  }
}

}  // namespace
}  // namespace swh::studio
