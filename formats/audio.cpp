// Audio metadata from the RIFF chunks (bext, iXML through libxml2, cue) and samples through
// libsndfile. The Broadcast WAV writer is broadcast_wav_writer.cpp, so that what only writes
// (the game's SDK) links neither.
#include "formats/audio.hpp"

#include <sndfile.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>

#include "core/file.hpp"
#include "core/media_time.hpp"
#include "core/rational.hpp"
#include "core/text.hpp"
#include "core/text_encoding.hpp"
#include "formats/byte_order.hpp"
#include "formats/xml_tree.hpp"
#include "swh/error.hpp"

namespace swh::formats {
namespace {

constexpr std::size_t kBextFixedSize = 602;  // EBU Tech 3285 v2, before the coding history
constexpr std::uint64_t kLargestMetadataChunk = 16u << 20;  // bigger bext/iXML/cue is damage

ErrorPosition at(const std::string& path, std::uint64_t offset) {
  ErrorPosition where;
  where.source = path;
  where.byte_offset = offset;
  return where;
}

std::uint32_t le32(const std::uint8_t* p) {
  return load_u32(p, ByteOrder::little);
}
std::uint64_t le64(const std::uint8_t* p) {
  return load_u64(p, ByteOrder::little);
}

std::string fixed_text(const std::uint8_t* p, std::size_t size) {
  std::string text(reinterpret_cast<const char*>(p), size);
  text = text.substr(0, text.find('\0'));
  while (!text.empty() && (text.back() == ' ' || text.back() == '\r' || text.back() == '\n'))
    text.pop_back();
  return text;
}

// The trimmed text of the document's first element of this name; nullopt when it has none.
std::optional<std::string> element_text(xmlNode* root, const char* name) {
  xmlNode* element = first_element(root, name);
  if (!element) return std::nullopt;
  std::string text = xml_text(element);
  const std::size_t b = text.find_first_not_of(" \t\r\n"), e = text.find_last_not_of(" \t\r\n");
  return b == std::string::npos ? std::string() : text.substr(b, e - b + 1);
}

std::optional<std::uint64_t> element_number(xmlNode* root, const char* name) {
  std::optional<std::string> text = element_text(root, name);
  if (!text || text->empty() || text->size() > 19 ||
      text->find_first_not_of("0123456789") != std::string::npos)
    return std::nullopt;
  return std::stoull(*text);
}

// `at` is the chunk's data in the file, for the warnings of `text`.
BroadcastExtension parse_bext(const std::vector<std::uint8_t>& d, FileTextDecoder& text,
                              std::uint64_t at) {
  const auto field = [&](std::size_t offset, std::size_t size, const char* name) {
    return text.decode(fixed_text(&d[offset], size), name, at + offset);
  };
  BroadcastExtension b;
  b.description = field(0, 256, "bext Description");
  b.originator = field(256, 32, "bext Originator");
  b.originator_reference = field(288, 32, "bext OriginatorReference");
  b.origination_date = field(320, 10, "bext OriginationDate");
  b.origination_time = field(330, 8, "bext OriginationTime");
  b.time_reference = le64(&d[338]);
  b.version = load_u16(&d[346], ByteOrder::little);
  bool umid_set =
      std::any_of(d.begin() + 348, d.begin() + 412, [](std::uint8_t v) { return v != 0; });
  if (umid_set) {
    static constexpr char kHex[] = "0123456789abcdef";
    for (std::size_t i = 348; i < 412; ++i) {
      b.umid += kHex[d[i] >> 4];
      b.umid += kHex[d[i] & 0xf];
    }
  }
  if (d.size() > kBextFixedSize)
    b.coding_history = field(kBextFixedSize, d.size() - kBextFixedSize, "bext CodingHistory");
  return b;
}

// The iXML chunk's fields, read with libxml2 in recovery mode: recorders pad the chunk with NULs
// and some write XML that is not quite well-formed. Nullopt when even that cannot be read.
std::optional<IxmlMetadata> parse_ixml(std::string xml, const std::string& source,
                                       std::uint64_t chunk_at, std::vector<std::string>& warnings) {
  xml = xml.substr(0, xml.find('\0'));
  const XmlRead read = read_xml(xml, source, XML_PARSE_RECOVER);
  xmlNode* root = read.doc ? xmlDocGetRootElement(read.doc.get()) : nullptr;
  if (!root) return std::nullopt;
  if (read.encoding_warning)
    warnings.push_back("the iXML chunk at byte " + std::to_string(chunk_at) + ": " +
                       *read.encoding_warning);
  IxmlMetadata m;
  m.project = element_text(root, "PROJECT").value_or("");
  m.scene = element_text(root, "SCENE").value_or("");
  m.take = element_text(root, "TAKE").value_or("");
  m.tape = element_text(root, "TAPE").value_or("");
  m.note = element_text(root, "NOTE").value_or("");
  m.timecode_rate = element_text(root, "TIMECODE_RATE").value_or("");
  m.timecode_flag = element_text(root, "TIMECODE_FLAG").value_or("");
  std::optional<std::uint64_t> low = element_number(root, "TIMESTAMP_SAMPLES_SINCE_MIDNIGHT_LO");
  std::optional<std::uint64_t> high = element_number(root, "TIMESTAMP_SAMPLES_SINCE_MIDNIGHT_HI");
  if (low) m.samples_since_midnight = *low + (high.value_or(0) << 32);
  if (std::optional<std::uint64_t> rate = element_number(root, "TIMESTAMP_SAMPLE_RATE");
      rate && *rate > 0 && *rate <= 10'000'000)
    m.timestamp_sample_rate = static_cast<int>(*rate);
  m.xml = std::move(xml);
  return m;
}

// Walks the RIFF (or RF64) chunks of a WAV file; other containers are left to libsndfile.
void read_riff_chunks(const std::string& path, AudioInfo& info) {
  std::ifstream in(path, std::ios::binary);
  std::uint64_t file_size = std::filesystem::file_size(path);
  std::uint8_t head[12];
  if (!in.read(reinterpret_cast<char*>(head), 12)) return;
  std::string riff(reinterpret_cast<char*>(head), 4), wave(reinterpret_cast<char*>(head + 8), 4);
  bool rf64 = riff == "RF64" || riff == "BW64";
  if ((riff != "RIFF" && !rf64) || wave != "WAVE") return;
  std::uint64_t riff_end =
      rf64 ? file_size : std::min<std::uint64_t>(file_size, 8 + std::uint64_t{le32(head + 4)});
  // A wrong RIFF size alone is a common writer slip (some count the first 8 bytes too); the
  // chunks themselves show whether anything is really missing.
  if (!rf64 && 8 + std::uint64_t{le32(head + 4)} != file_size &&
      8 + std::uint64_t{le32(head + 4)} != file_size + 1) {
    info.warnings.push_back("the RIFF header says the file has " +
                            std::to_string(le32(head + 4) + 8ull) + " bytes, but it has " +
                            std::to_string(file_size));
  }
  std::map<std::string, std::uint64_t> large_sizes;  // from ds64
  std::map<std::uint32_t, std::string> labels;
  FileTextDecoder text;
  std::uint64_t pos = 12;
  while (pos + 8 <= riff_end) {
    std::uint8_t header[8];
    in.seekg(static_cast<std::streamoff>(pos));
    if (!in.read(reinterpret_cast<char*>(header), 8)) break;
    std::string id(reinterpret_cast<char*>(header), 4);
    std::uint64_t size = le32(header + 4);
    if (rf64 && size == 0xffffffffu) {
      auto it = large_sizes.find(id);
      if (it == large_sizes.end())
        throw Error(Errc::format_error,
                    "chunk '" + id + "' has the RF64 size marker but ds64 gives no size for it",
                    at(path, pos), "the file is damaged");
      size = it->second;
    }
    bool printable =
        std::all_of(id.begin(), id.end(), [](char c) { return c >= 0x20 && c < 0x7f; });
    if (!printable) {
      info.warnings.push_back("unreadable chunk id at byte " + std::to_string(pos) +
                              "; the rest of the file is not examined");
      break;
    }
    info.chunks.push_back(id);
    std::uint64_t data_at = pos + 8;
    if (data_at + size > file_size) {
      info.truncation = "chunk '" + id + "' at byte " + std::to_string(pos) + " claims " +
                        std::to_string(size) + " bytes but only " +
                        std::to_string(file_size - data_at) + " remain";
      info.warnings.push_back(info.truncation + ": the file is truncated");
    }
    bool wanted = id == "bext" || id == "iXML" || id == "cue " || id == "LIST" || id == "ds64";
    if (wanted && size <= kLargestMetadataChunk && data_at + size <= file_size) {
      std::vector<std::uint8_t> data(static_cast<std::size_t>(size));
      in.read(reinterpret_cast<char*>(data.data()), static_cast<std::streamsize>(size));
      if (id == "ds64" && size >= 28) {
        large_sizes["RIFF"] = le64(&data[0]);
        large_sizes["data"] = le64(&data[8]);
        std::uint32_t table = le32(&data[24]);
        for (std::uint32_t t = 0; t < table && 28 + 12 * (t + 1) <= size; ++t) {
          const std::uint8_t* entry = &data[28 + 12 * t];
          large_sizes[std::string(reinterpret_cast<const char*>(entry), 4)] = le64(entry + 4);
        }
      } else if (id == "bext") {
        if (size < kBextFixedSize) {
          info.warnings.push_back("the bext chunk at byte " + std::to_string(pos) + " has " +
                                  std::to_string(size) +
                                  " bytes, fewer than the 602 its fields need; it is ignored");
        } else {
          info.bext = parse_bext(data, text, data_at);
        }
      } else if (id == "iXML") {
        info.ixml = parse_ixml(std::string(data.begin(), data.end()), path, pos, info.warnings);
        if (!info.ixml) {
          info.warnings.push_back("the iXML chunk at byte " + std::to_string(pos) +
                                  " is not XML swh can read; its timecode rate and timestamp "
                                  "are not used");
        }
      } else if (id == "cue " && size >= 4) {
        std::uint32_t count = le32(&data[0]);
        for (std::uint32_t c = 0; c < count && 4 + 24 * (c + 1) <= size; ++c) {
          const std::uint8_t* point = &data[4 + 24 * c];
          info.cues.push_back({le32(point), le32(point + 20), ""});
        }
      } else if (id == "LIST" && size >= 4 && std::memcmp(&data[0], "adtl", 4) == 0) {
        for (std::size_t sub = 4; sub + 8 <= size;) {
          std::uint32_t sub_size = le32(&data[sub + 4]);
          if (sub + 8 + sub_size > size) break;
          if (std::memcmp(&data[sub], "labl", 4) == 0 && sub_size >= 4) {
            const std::uint32_t cue_id = le32(&data[sub + 8]);
            labels[cue_id] =
                text.decode(fixed_text(&data[sub + 12], sub_size - 4),
                            "the label of cue " + std::to_string(cue_id), data_at + sub + 12);
          }
          sub += 8 + sub_size + (sub_size & 1);
        }
      }
    }
    pos = data_at + size + (size & 1);
  }
  for (CueMarker& cue : info.cues) {
    if (auto it = labels.find(cue.id); it != labels.end()) cue.label = it->second;
  }
  if (std::optional<std::string> w = text.warning()) info.warnings.push_back(*w);
}

std::string container_name(int format) {
  switch (format & SF_FORMAT_TYPEMASK) {
    case SF_FORMAT_WAV:
      return "WAV";
    case SF_FORMAT_WAVEX:
      return "WAV (extensible)";
    case SF_FORMAT_RF64:
      return "RF64";
    case SF_FORMAT_W64:
      return "Wave64";
    case SF_FORMAT_FLAC:
      return "FLAC";
    case SF_FORMAT_AIFF:
      return "AIFF";
    case SF_FORMAT_CAF:
      return "CAF";
    case SF_FORMAT_OGG:
      return "Ogg";
    case SF_FORMAT_RAW:
      return "raw";
    default:
      return "audio";
  }
}

std::string encoding_name(int format) {
  switch (format & SF_FORMAT_SUBMASK) {
    case SF_FORMAT_PCM_S8:
      return "PCM 8-bit";
    case SF_FORMAT_PCM_U8:
      return "PCM 8-bit unsigned";
    case SF_FORMAT_PCM_16:
      return "PCM 16-bit";
    case SF_FORMAT_PCM_24:
      return "PCM 24-bit";
    case SF_FORMAT_PCM_32:
      return "PCM 32-bit";
    case SF_FORMAT_FLOAT:
      return "float 32-bit";
    case SF_FORMAT_DOUBLE:
      return "float 64-bit";
    case SF_FORMAT_ULAW:
      return "µ-law";
    case SF_FORMAT_ALAW:
      return "A-law";
    case SF_FORMAT_VORBIS:
      return "Vorbis";
    default:
      return "compressed";
  }
}

// An open libsndfile handle that closes itself.
class SoundFile {
 public:
  explicit SoundFile(const std::string& path) : path_(path) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec))
      throw Error(Errc::not_found, "no such file", at(path, 0), "check the path");
    if (std::filesystem::is_directory(path, ec))
      throw Error(Errc::io_error, "is a folder, not a file", at(path, 0), "name a file inside it");
    std::memset(&info_, 0, sizeof info_);
    file_ = sf_open(path.c_str(), SFM_READ, &info_);
    if (file_ == nullptr) {
      ErrorPosition where;
      where.source = path;
      throw Error(Errc::format_error,
                  std::string("libsndfile cannot read it: ") + sf_strerror(nullptr), where,
                  "swh reads WAV, Broadcast WAV, RF64, FLAC and AIFF");
    }
  }
  ~SoundFile() { sf_close(file_); }
  SoundFile(const SoundFile&) = delete;
  SoundFile& operator=(const SoundFile&) = delete;

  const SF_INFO& info() const { return info_; }
  // Reads up to `frames` frames; fewer at the end of the file.
  sf_count_t read(float* out, sf_count_t frames) { return sf_readf_float(file_, out, frames); }

 private:
  std::string path_;
  SF_INFO info_;
  SNDFILE* file_ = nullptr;
};

}  // namespace

std::optional<FrameRate> IxmlMetadata::frame_rate() const {
  if (timecode_rate.empty()) return std::nullopt;
  try {
    bool drop = timecode_flag == "DF";
    return FrameRate::of(Rational::parse(timecode_rate), drop);
  } catch (const Error&) {
    return std::nullopt;
  }
}

std::optional<StartTimecode> AudioInfo::start_timecode() const {
  std::optional<std::uint64_t> samples;
  std::string from;
  if (bext) {
    samples = bext->time_reference;
    from = "bext TimeReference";
  } else if (ixml && ixml->samples_since_midnight) {
    samples = ixml->samples_since_midnight;
    from = "iXML TIMESTAMP_SAMPLES_SINCE_MIDNIGHT";
  }
  std::optional<FrameRate> rate = ixml ? ixml->frame_rate() : std::nullopt;
  if (!samples || !rate || sample_rate <= 0) return std::nullopt;
  int clock = ixml && ixml->timestamp_sample_rate ? *ixml->timestamp_sample_rate : sample_rate;
  std::int64_t frame = frame_containing_sample(static_cast<std::int64_t>(*samples), *rate, clock);
  StartTimecode start;
  start.timecode = Timecode::from_frame_count(frame, *rate);
  start.samples_since_midnight = *samples;
  start.source = from + " at the iXML TIMECODE_RATE " + ixml->timecode_rate +
                 (ixml->timecode_flag.empty() ? "" : " " + ixml->timecode_flag);
  return start;
}

std::string AudioInfo::timecode_problem() const {
  if (start_timecode()) return {};
  bool has_samples = bext.has_value() || (ixml && ixml->samples_since_midnight);
  if (!has_samples)
    return "the file carries no timecode: it has neither a bext chunk nor an iXML timestamp";
  std::uint64_t samples = bext ? bext->time_reference : *ixml->samples_since_midnight;
  std::string time_of_day =
      sample_rate > 0 ? " (" +
                            to_decimal_string(
                                Rational::of(static_cast<std::int64_t>(samples), sample_rate), 3) +
                            " s after midnight)"
                      : "";
  if (ixml && !ixml->timecode_rate.empty()) {
    return "TimeReference " + std::to_string(samples) + time_of_day +
           ", but the iXML TIMECODE_RATE '" + ixml->timecode_rate + "' is not a rate swh knows";
  }
  return "TimeReference " + std::to_string(samples) + " samples" + time_of_day +
         ", but no frame rate to label it with: the file has no iXML TIMECODE_RATE";
}

AudioInfo read_audio_info(const std::string& path) {
  SoundFile sound(path);
  AudioInfo info;
  info.source = path;
  info.container = container_name(sound.info().format);
  info.encoding = encoding_name(sound.info().format);
  info.sample_rate = sound.info().samplerate;
  info.channels = sound.info().channels;
  info.frames = sound.info().frames;
  read_riff_chunks(path, info);
  return info;
}

std::vector<float> read_audio_samples(const std::string& path, std::int64_t max_frames) {
  SoundFile sound(path);
  sf_count_t frames =
      max_frames >= 0 ? std::min<sf_count_t>(max_frames, sound.info().frames) : sound.info().frames;
  std::vector<float> samples(static_cast<std::size_t>(frames) *
                             static_cast<std::size_t>(sound.info().channels));
  sf_count_t got = sound.read(samples.data(), frames);
  samples.resize(static_cast<std::size_t>(got) * static_cast<std::size_t>(sound.info().channels));
  return samples;
}

std::vector<float> read_audio_channel(const std::string& path, int channel) {
  SoundFile sound(path);
  int channels = sound.info().channels;
  if (channel < 0 || channel >= channels) {
    throw Error(
        Errc::invalid_argument,
        "channel " + std::to_string(channel + 1) + " of a file with " + std::to_string(channels),
        at(path, 0), "channels are numbered from 1");
  }
  std::vector<float> out;
  out.reserve(static_cast<std::size_t>(sound.info().frames));
  constexpr sf_count_t kBlock = 65536;
  std::vector<float> block(static_cast<std::size_t>(kBlock) * static_cast<std::size_t>(channels));
  while (true) {
    sf_count_t got = sound.read(block.data(), kBlock);
    for (sf_count_t f = 0; f < got; ++f)
      out.push_back(block[static_cast<std::size_t>(f * channels + channel)]);
    if (got < kBlock) break;
  }
  return out;
}

}  // namespace swh::formats
