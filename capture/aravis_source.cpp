#include "capture/aravis_source.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <vector>

#include <arv.h>

#include "swh/error.hpp"

namespace swh::capture {
namespace {

// A GError that frees itself; `check` turns one into swh::Error.
struct GErrorHolder {
  GError* error = nullptr;
  ~GErrorHolder() {
    if (error) g_error_free(error);
  }
  GError** out() { return &error; }
  std::string message() const { return error && error->message ? error->message : "unknown"; }
};

std::int64_t real_time_now_ns() {
  timespec t{};
  clock_gettime(CLOCK_REALTIME, &t);
  return std::int64_t{t.tv_sec} * 1'000'000'000 + t.tv_nsec;
}

// The address of this host's interface that reaches `device`: a connected UDP socket's own
// address (connecting a datagram socket sends nothing).
std::string local_address_towards(const std::string& device) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(3956);  // GVCP
  if (fd < 0 || ::inet_pton(AF_INET, device.c_str(), &to.sin_addr) != 1 ||
      ::connect(fd, reinterpret_cast<sockaddr*>(&to), sizeof to) != 0) {
    if (fd >= 0) ::close(fd);
    throw Error(Errc::not_found, "no route to the camera at " + device, ErrorPosition::of(device),
                "check the camera's address and the network interface it is on");
  }
  sockaddr_in self{};
  socklen_t length = sizeof self;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&self), &length);
  ::close(fd);
  char text[INET_ADDRSTRLEN] = {};
  ::inet_ntop(AF_INET, &self.sin_addr, text, sizeof text);
  return text;
}

std::optional<PixelLayout> layout_of(ArvPixelFormat format) {
  switch (format) {
    case ARV_PIXEL_FORMAT_MONO_8:
      return PixelLayout::mono8;
    case ARV_PIXEL_FORMAT_BAYER_RG_8:
      return PixelLayout::bayer_rggb8;
    case ARV_PIXEL_FORMAT_BAYER_GR_8:
      return PixelLayout::bayer_grbg8;
    case ARV_PIXEL_FORMAT_BAYER_GB_8:
      return PixelLayout::bayer_gbrg8;
    case ARV_PIXEL_FORMAT_BAYER_BG_8:
      return PixelLayout::bayer_bggr8;
    case ARV_PIXEL_FORMAT_YUV_422_YUYV_PACKED:
      return PixelLayout::yuyv;
    default:
      return std::nullopt;
  }
}

class AravisSource final : public FrameSource {
 public:
  AravisSource(ArvCamera* camera, std::string description)
      : camera_(camera), description_(std::move(description)) {}
  ~AravisSource() override {
    stop();
    if (stream_) g_object_unref(stream_);
    g_object_unref(camera_);
  }

  void configure(const CameraSettings& settings) {
    GErrorHolder e;
    if (!settings.pixel_format.empty()) {
      guint n = 0;
      const char** offered =
          arv_camera_dup_available_pixel_formats_as_strings(camera_, &n, nullptr);
      std::string list;
      bool found = false;
      for (guint i = 0; offered && i < n; ++i) {
        list += (list.empty() ? "" : ", ") + std::string(offered[i]);
        found |= settings.pixel_format == offered[i];
      }
      g_free(offered);
      if (!found) refuse("pixel format " + settings.pixel_format, "it offers " + list);
      arv_camera_set_pixel_format_from_string(camera_, settings.pixel_format.c_str(), e.out());
      if (e.error) refuse("pixel format " + settings.pixel_format, e.message());
    }
    if (settings.width > 0 || settings.height > 0) {
      gint x = 0, y = 0, w = 0, h = 0, wmin = 0, wmax = 0, hmin = 0, hmax = 0;
      arv_camera_get_region(camera_, &x, &y, &w, &h, nullptr);
      arv_camera_get_width_bounds(camera_, &wmin, &wmax, nullptr);
      arv_camera_get_height_bounds(camera_, &hmin, &hmax, nullptr);
      const int want_w = settings.width > 0 ? settings.width : w;
      const int want_h = settings.height > 0 ? settings.height : h;
      if (want_w < wmin || want_w > wmax || want_h < hmin || want_h > hmax) {
        refuse("a size of " + std::to_string(want_w) + "x" + std::to_string(want_h),
               "it offers widths " + std::to_string(wmin) + "–" + std::to_string(wmax) +
                   " and heights " + std::to_string(hmin) + "–" + std::to_string(hmax));
      }
      arv_camera_set_region(camera_, 0, 0, want_w, want_h, e.out());
      if (e.error)
        refuse("a size of " + std::to_string(want_w) + "x" + std::to_string(want_h), e.message());
    }
    if (settings.fps > 0) {
      double low = 0, high = 0;
      arv_camera_get_frame_rate_bounds(camera_, &low, &high, nullptr);
      if (settings.fps < low || settings.fps > high) {
        refuse("a frame rate of " + std::to_string(settings.fps) + " fps",
               "it offers " + std::to_string(low) + "–" + std::to_string(high) + " fps");
      }
      arv_camera_set_frame_rate(camera_, settings.fps, e.out());
      if (e.error) refuse("a frame rate of " + std::to_string(settings.fps), e.message());
    }
    if (settings.exposure_us) {
      double low = 0, high = 0;
      arv_camera_get_exposure_time_bounds(camera_, &low, &high, nullptr);
      if (*settings.exposure_us < low || *settings.exposure_us > high) {
        refuse("an exposure of " + std::to_string(*settings.exposure_us) + " µs",
               "it offers " + std::to_string(low) + "–" + std::to_string(high) + " µs");
      }
      arv_camera_set_exposure_time(camera_, *settings.exposure_us, e.out());
      if (e.error) refuse("an exposure of " + std::to_string(*settings.exposure_us), e.message());
    }
    ArvPixelFormat format = arv_camera_get_pixel_format(camera_, nullptr);
    const std::optional<PixelLayout> layout = layout_of(format);
    if (!layout) {
      refuse(std::string("its pixel format ") +
                 arv_camera_get_pixel_format_as_string(camera_, nullptr),
             "swh records Mono8, Bayer*8 and YUV422 (YUYV); set one with --pixel-format");
    }
    layout_ = *layout;
    gint x = 0, y = 0;
    arv_camera_get_region(camera_, &x, &y, &width_, &height_, nullptr);
    fps_ = arv_camera_get_frame_rate(camera_, nullptr);
    if (!(fps_ > 0)) fps_ = settings.fps > 0 ? settings.fps : 25;
  }

  void open_stream() {
    GErrorHolder e;
    if (arv_camera_is_gv_device(camera_)) {
      // The largest packet the path carries (jumbo frames where the switch has them).
      arv_camera_gv_auto_packet_size(camera_, nullptr);
    }
    stream_ = arv_camera_create_stream(camera_, nullptr, nullptr, e.out());
    if (!stream_) {
      throw Error(Errc::io_error, "cannot open the camera's stream: " + e.message(),
                  ErrorPosition::of(description_), "check that no other program streams from it");
    }
    payload_ = arv_camera_get_payload(camera_, nullptr);
    if (ARV_IS_GV_STREAM(stream_)) {
      // Resend on, a socket buffer of two frames, and patience for a resent packet of a few
      // frame periods: a frame is given up only when its packets truly are lost.
      const auto period_us = static_cast<guint>(1e6 / fps_);
      g_object_set(stream_, "packet-resend", ARV_GV_STREAM_PACKET_RESEND_ALWAYS, "socket-buffer",
                   ARV_GV_STREAM_SOCKET_BUFFER_FIXED, "socket-buffer-size",
                   static_cast<gint>(std::min<std::size_t>(2 * payload_, 64u << 20)),
                   "packet-timeout", std::max(20000u, period_us / 2), "frame-retention",
                   std::max(200000u, 4 * period_us), nullptr);
    }
    // About a second of frames, at least 16: the writer may stall on a disk for that long.
    const int buffers = std::clamp(static_cast<int>(std::ceil(fps_)), 16, 240);
    memory_.resize(static_cast<std::size_t>(buffers));
    for (std::vector<std::uint8_t>& m : memory_) {
      m.assign(payload_, 0);
      arv_stream_push_buffer(stream_, arv_buffer_new(payload_, m.data()));
    }
  }

  std::string description() const override { return description_; }
  ClockSource clock() const override { return ClockSource::camera; }
  double fps() const override { return fps_; }
  int width() const override { return width_; }
  int height() const override { return height_; }
  PixelLayout layout() const override { return layout_; }

  void start() override {
    GErrorHolder e;
    arv_camera_set_acquisition_mode(camera_, ARV_ACQUISITION_MODE_CONTINUOUS, nullptr);
    arv_camera_start_acquisition(camera_, e.out());
    if (e.error) {
      throw Error(Errc::io_error, "the camera does not start: " + e.message(),
                  ErrorPosition::of(description_), "check the camera's settings and link");
    }
    running_ = true;
  }

  std::optional<CapturedFrame> next(std::chrono::milliseconds timeout) override {
    give_back();
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (true) {
      const auto left = std::chrono::duration_cast<std::chrono::microseconds>(
          deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) return std::nullopt;
      ArvBuffer* buffer =
          arv_stream_timeout_pop_buffer(stream_, static_cast<guint64>(left.count()));
      if (!buffer) return std::nullopt;
      const ArvBufferStatus status = arv_buffer_get_status(buffer);
      if (status != ARV_BUFFER_STATUS_SUCCESS && status != ARV_BUFFER_STATUS_MISSING_PACKETS &&
          status != ARV_BUFFER_STATUS_TIMEOUT) {
        arv_stream_push_buffer(stream_, buffer);
        continue;
      }
      const std::optional<std::uint64_t> id = frame_number(arv_buffer_get_frame_id(buffer));
      if (!id) {
        // A frame older than one already delivered (completed late): its place is gone.
        arv_stream_push_buffer(stream_, buffer);
        ++late_frames_;
        continue;
      }
      held_ = buffer;
      CapturedFrame f;
      f.frame_id = *id;
      if (const guint64 t = arv_buffer_get_timestamp(buffer); t != 0) {
        f.device_ns = static_cast<std::int64_t>(t);
      } else if (last_device_ns_) {
        // Its leader packet, which carries the timestamp, was lost: the time its number implies.
        f.device_ns =
            *last_device_ns_ + std::llround(static_cast<double>(*id - last_id_) * 1e9 / fps_);
      }
      if (f.device_ns && (!last_device_ns_ || *f.device_ns > *last_device_ns_))
        last_device_ns_ = f.device_ns;
      last_id_ = *id;
      // Aravis stamps arrival with the real-time clock; a stamp far from it is not that.
      const std::int64_t now = real_time_now_ns();
      const auto system = static_cast<std::int64_t>(arv_buffer_get_system_timestamp(buffer));
      f.host_ns = std::llabs(now - system) < 10'000'000'000 ? system : now;
      f.complete = status == ARV_BUFFER_STATUS_SUCCESS;
      f.width = width_;
      f.height = height_;
      f.layout = layout_;
      // The buffer's own memory, whole: an incomplete frame has the packets that came in their
      // places and zeros where packets were lost (Aravis reports no size for it then).
      std::size_t size = 0;
      const auto* data = static_cast<const std::uint8_t*>(arv_buffer_get_data(buffer, &size));
      f.data = {data, std::min(payload_, static_cast<std::size_t>(width_) * height_ *
                                             (layout_ == PixelLayout::yuyv ? 2 : 1))};
      return f;
    }
  }

  void stop() override {
    give_back();
    if (running_) {
      arv_camera_stop_acquisition(camera_, nullptr);
      running_ = false;
    }
  }

  SourceStatistics statistics() const override {
    SourceStatistics s;
    if (!stream_) return s;
    guint64 completed = 0, failures = 0, underruns = 0;
    arv_stream_get_statistics(stream_, &completed, &failures, &underruns);
    s.completed = completed;
    s.failures = failures;
    s.underruns = underruns;
    s.failures += late_frames_;
    if (ARV_IS_GV_STREAM(stream_)) {
      guint64 resent = 0, missing = 0;
      arv_gv_stream_get_statistics(ARV_GV_STREAM(stream_), &resent, &missing);
      s.resent_packets = resent;
      s.missing_packets = missing;
    }
    return s;
  }

 private:
  // The camera's frame id as a count that only grows: GigE Vision 1.x block ids are 16 bits,
  // wrap past 65535 to 1, and are 0 for a frame whose leader packet was lost. Nullopt for a
  // frame older than the last one delivered.
  std::optional<std::uint64_t> frame_number(std::uint64_t raw) {
    if (last_id_ == 0) {
      last_raw_ = raw;
      return raw == 0 ? 1 : raw;
    }
    if (raw == 0) {
      last_raw_ = last_raw_ == 65535 ? 1 : last_raw_ + 1;
      return last_id_ + 1;
    }
    std::uint64_t step = 0;
    if (raw < 65536 && last_raw_ < 65536) {
      step = (raw + 65536 - last_raw_) % 65536;
      if (raw < last_raw_ && step > 0) step -= 1;  // the wrap skips block id 0
      if (step == 0 || step > 32768) return std::nullopt;
    } else {
      if (raw <= last_raw_) return std::nullopt;
      step = raw - last_raw_;
    }
    last_raw_ = raw;
    return last_id_ + step;
  }

  [[noreturn]] void refuse(const std::string& what, const std::string& offered) const {
    throw Error(Errc::unsupported, "the camera refuses " + what, ErrorPosition::of(description_),
                offered);
  }
  void give_back() {
    if (held_) {
      // Zeros, so that packets lost in its next frame are not the old frame's.
      std::size_t size = 0;
      std::memset(const_cast<void*>(arv_buffer_get_data(held_, &size)), 0, payload_);
      arv_stream_push_buffer(stream_, held_);
      held_ = nullptr;
    }
  }

  ArvCamera* camera_;
  ArvStream* stream_ = nullptr;
  ArvBuffer* held_ = nullptr;
  std::string description_;
  PixelLayout layout_ = PixelLayout::mono8;
  int width_ = 0, height_ = 0;
  double fps_ = 0;
  std::size_t payload_ = 0;
  std::vector<std::vector<std::uint8_t>> memory_;  // the buffers' memory, ours to zero
  std::uint64_t last_raw_ = 0, last_id_ = 0, late_frames_ = 0;
  std::optional<std::int64_t> last_device_ns_;
  bool running_ = false;
};

}  // namespace

std::unique_ptr<FrameSource> open_aravis_camera(const CameraAddress& where,
                                                const CameraSettings& settings) {
  // Aravis's device and GenICam set-up is not safe from several threads at once (two cameras
  // opened together mixed their registers up): one camera is opened at a time.
  static std::mutex opening;
  std::lock_guard lock(opening);
  GErrorHolder e;
  ArvCamera* camera = nullptr;
  std::string description;
  if (!where.address.empty()) {
    const std::string local = local_address_towards(where.address);
    GInetAddress* interface_address = g_inet_address_new_from_string(local.c_str());
    GInetAddress* device_address = g_inet_address_new_from_string(where.address.c_str());
    ArvDevice* device = arv_gv_device_new(interface_address, device_address, e.out());
    g_object_unref(interface_address);
    g_object_unref(device_address);
    if (!device) {
      throw Error(Errc::not_found,
                  "no GigE Vision camera answers at " + where.address + ": " + e.message(),
                  ErrorPosition::of(where.address),
                  "check the camera's power, address and network (arv-tool-0.8 lists cameras)");
    }
    camera = arv_camera_new_with_device(device, e.out());
    g_object_unref(device);
    description = "GigE Vision camera at " + where.address;
  } else {
    camera = arv_camera_new(where.device_id.c_str(), e.out());
    description = "camera " + where.device_id;
  }
  if (!camera) {
    throw Error(Errc::not_found, "cannot open the " + description + ": " + e.message(),
                ErrorPosition::of(where.address.empty() ? where.device_id : where.address),
                "check that it is connected and not controlled by another host");
  }
  if (const char* serial = arv_camera_get_device_serial_number(camera, nullptr); serial && *serial)
    description += " (serial " + std::string(serial) + ")";
  auto source = std::make_unique<AravisSource>(camera, description);
  source->configure(settings);
  source->open_stream();
  return source;
}

void use_only_aravis_fake_interface() {
  static std::once_flag once;
  std::call_once(once, [] {
    for (unsigned i = 0; i < arv_get_n_interfaces(); ++i) {
      const std::string id = arv_get_interface_id(i);
      if (id != "Fake") arv_disable_interface(id.c_str());
    }
    arv_enable_interface("Fake");
  });
}

}  // namespace swh::capture
