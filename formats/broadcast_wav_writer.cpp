// The Broadcast WAV writer: fmt (PCM or float), bext, iXML and data, RF64 with ds64 past 4 GiB.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "core/file.hpp"
#include "core/text.hpp"
#include "formats/audio.hpp"
#include "formats/byte_order.hpp"
#include "swh/error.hpp"

namespace swh::formats {

namespace {

class LittleEndianWriter {
 public:
  void u16(std::uint16_t v) { put(v); }
  void u32(std::uint32_t v) { put(v); }
  void u64(std::uint64_t v) { put(v); }
  void text(const std::string& s) { bytes += s; }
  void fixed(const std::string& s, std::size_t size) {
    bytes += s.substr(0, size) + std::string(size - std::min(size, s.size()), '\0');
  }
  std::string bytes;

 private:
  template <typename Unsigned>
  void put(Unsigned v) {
    std::uint8_t b[sizeof(Unsigned)];
    store<Unsigned>(v, b, ByteOrder::little);
    bytes.append(reinterpret_cast<const char*>(b), sizeof b);
  }
};

std::string ixml_document(const IxmlMetadata& m, int sample_rate,
                          std::optional<std::uint64_t> samples) {
  std::string xml =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<BWFXML>\n  <IXML_VERSION>2.10</IXML_VERSION>\n";
  auto element = [&](const char* tag, const std::string& value) {
    if (!value.empty())
      xml += std::string("  <") + tag + ">" + escape_markup(value) + "</" + tag + ">\n";
  };
  element("PROJECT", m.project);
  element("SCENE", m.scene);
  element("TAKE", m.take);
  element("TAPE", m.tape);
  element("NOTE", m.note);
  xml += "  <SPEED>\n";
  if (!m.timecode_rate.empty())
    xml += "    <TIMECODE_RATE>" + escape_markup(m.timecode_rate) + "</TIMECODE_RATE>\n";
  if (!m.timecode_flag.empty())
    xml += "    <TIMECODE_FLAG>" + escape_markup(m.timecode_flag) + "</TIMECODE_FLAG>\n";
  std::optional<std::uint64_t> stamp = samples ? samples : m.samples_since_midnight;
  if (stamp) {
    xml += "    <TIMESTAMP_SAMPLES_SINCE_MIDNIGHT_HI>" + std::to_string(*stamp >> 32) +
           "</TIMESTAMP_SAMPLES_SINCE_MIDNIGHT_HI>\n";
    xml += "    <TIMESTAMP_SAMPLES_SINCE_MIDNIGHT_LO>" + std::to_string(*stamp & 0xffffffffu) +
           "</TIMESTAMP_SAMPLES_SINCE_MIDNIGHT_LO>\n";
    xml +=
        "    <TIMESTAMP_SAMPLE_RATE>" + std::to_string(sample_rate) + "</TIMESTAMP_SAMPLE_RATE>\n";
  }
  xml += "  </SPEED>\n</BWFXML>\n";
  return xml;
}

void chunk(LittleEndianWriter& out, const char* id, const std::string& data) {
  out.text(id);
  out.u32(static_cast<std::uint32_t>(data.size()));
  out.text(data);
  if (data.size() & 1) out.bytes.push_back('\0');
}

}  // namespace

void write_broadcast_wav(const std::string& path, std::span<const float> interleaved,
                         const BroadcastWavOptions& o) {
  if (o.channels < 1 || o.sample_rate < 1 || (o.bits != 16 && o.bits != 24 && o.bits != 32) ||
      (o.floating_point && o.bits != 32)) {
    throw Error(Errc::invalid_argument,
                "cannot write " + std::to_string(o.channels) + " channel(s) of " +
                    std::to_string(o.bits) + "-bit " + (o.floating_point ? "float" : "PCM") +
                    " at " + std::to_string(o.sample_rate) + " Hz",
                {}, "use 16, 24 or 32 bits of PCM, or 32 of float, and at least one channel");
  }
  if (interleaved.size() % static_cast<std::size_t>(o.channels) != 0) {
    throw Error(Errc::invalid_argument, std::to_string(interleaved.size()) +
                                            " samples do not divide into " +
                                            std::to_string(o.channels) + " channels");
  }
  const std::uint64_t bytes_per_sample = static_cast<std::uint64_t>(o.bits / 8);
  const std::uint64_t data_size = interleaved.size() * bytes_per_sample;
  LittleEndianWriter meta;
  {
    LittleEndianWriter fmt;
    fmt.u16(o.floating_point ? 3 : 1);  // WAVE_FORMAT_IEEE_FLOAT or PCM
    fmt.u16(static_cast<std::uint16_t>(o.channels));
    fmt.u32(static_cast<std::uint32_t>(o.sample_rate));
    fmt.u32(static_cast<std::uint32_t>(o.sample_rate * o.channels *
                                       static_cast<int>(bytes_per_sample)));
    fmt.u16(static_cast<std::uint16_t>(o.channels * static_cast<int>(bytes_per_sample)));
    fmt.u16(static_cast<std::uint16_t>(o.bits));
    if (o.floating_point) fmt.u16(0);  // cbSize: formats other than PCM carry it
    chunk(meta, "fmt ", fmt.bytes);
  }
  if (o.floating_point) {  // and a fact chunk with their length in sample frames
    LittleEndianWriter fact;
    fact.u32(static_cast<std::uint32_t>(std::min<std::uint64_t>(
        interleaved.size() / static_cast<std::size_t>(o.channels), 0xffffffffu)));
    chunk(meta, "fact", fact.bytes);
  }
  if (o.bext) {
    const BroadcastExtension& b = *o.bext;
    LittleEndianWriter bext;
    bext.fixed(b.description, 256);
    bext.fixed(b.originator, 32);
    bext.fixed(b.originator_reference, 32);
    bext.fixed(b.origination_date, 10);
    bext.fixed(b.origination_time, 8);
    bext.u64(b.time_reference);
    bext.u16(static_cast<std::uint16_t>(std::max(b.version, 1)));
    bext.fixed("", 64 + 10 + 180);  // UMID, loudness fields, reserved
    bext.text(b.coding_history);
    chunk(meta, "bext", bext.bytes);
  }
  if (o.ixml) {
    std::optional<std::uint64_t> stamp =
        o.bext ? std::optional<std::uint64_t>(o.bext->time_reference) : std::nullopt;
    chunk(meta, "iXML", ixml_document(*o.ixml, o.sample_rate, stamp));
  }
  const bool rf64 = o.rf64 || 4 + 36 + meta.bytes.size() + 8 + data_size > 0xffffffffull;
  LittleEndianWriter head;
  if (rf64) {
    head.text("RF64");
    head.u32(0xffffffffu);
    head.text("WAVE");
    head.text("ds64");
    head.u32(28);
    head.u64(4 + 36 + meta.bytes.size() + 8 + data_size);
    head.u64(data_size);
    head.u64(interleaved.size() / static_cast<std::size_t>(o.channels));
    head.u32(0);
  } else {
    head.text("RIFF");
    head.u32(static_cast<std::uint32_t>(4 + meta.bytes.size() + 8 + data_size + (data_size & 1)));
    head.text("WAVE");
  }
  head.text(meta.bytes);
  head.text("data");
  head.u32(rf64 ? 0xffffffffu : static_cast<std::uint32_t>(data_size));

  std::ofstream out(path, std::ios::binary);
  out.write(head.bytes.data(), static_cast<std::streamsize>(head.bytes.size()));
  const double full_scale = std::ldexp(1.0, o.bits - 1) - 1.0;
  std::string block;
  block.reserve(1 << 20);
  for (std::size_t i = 0; i < interleaved.size(); ++i) {
    std::uint32_t word = 0;
    if (o.floating_point) {
      word = std::bit_cast<std::uint32_t>(interleaved[i]);
    } else {
      double v = std::clamp(static_cast<double>(interleaved[i]), -1.0, 1.0);
      word = static_cast<std::uint32_t>(static_cast<std::int32_t>(std::lrint(v * full_scale)));
    }
    for (int b = 0; b < o.bits / 8; ++b) block.push_back(static_cast<char>(word >> (8 * b)));
    if (block.size() >= (1 << 20)) {
      out.write(block.data(), static_cast<std::streamsize>(block.size()));
      block.clear();
    }
  }
  if (data_size & 1) block.push_back('\0');
  out.write(block.data(), static_cast<std::streamsize>(block.size()));
  finish_writing(out, path);
}

}  // namespace swh::formats
