#include "capture/v4l2_source.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "swh/error.hpp"

namespace swh::capture {
namespace {

std::int64_t ns_of(const timespec& t) {
  return std::int64_t{t.tv_sec} * 1'000'000'000 + t.tv_nsec;
}

int xioctl(int fd, unsigned long request, void* argument) {
  int rc;
  do {
    rc = ::ioctl(fd, request, argument);
  } while (rc < 0 && errno == EINTR);
  return rc;
}

std::string mode_list(const std::vector<V4l2Mode>& offered) {
  std::string list;
  for (const V4l2Mode& m : offered) {
    if (!list.empty()) list += ", ";
    list += fourcc_name(m.fourcc) + " " + std::to_string(m.width) + "x" + std::to_string(m.height);
  }
  return list.empty() ? "nothing" : list;
}

}  // namespace

std::string fourcc_name(std::uint32_t fourcc) {
  std::string name;
  for (int i = 0; i < 4; ++i) name += static_cast<char>((fourcc >> (8 * i)) & 0xff);
  return name;
}

std::optional<std::uint32_t> fourcc_of(const std::string& name) {
  if (name.size() != 4) return std::nullopt;
  std::uint32_t fourcc = 0;
  for (int i = 0; i < 4; ++i) {
    const auto c = static_cast<unsigned char>(name[static_cast<std::size_t>(i)]);
    if (c < 0x20 || c > 0x7e) return std::nullopt;
    fourcc |= std::uint32_t{c} << (8 * i);
  }
  return fourcc;
}

std::optional<PixelLayout> layout_of_fourcc(std::uint32_t fourcc) {
  switch (fourcc) {
    case V4L2_PIX_FMT_MJPEG:
    case V4L2_PIX_FMT_JPEG:
      return PixelLayout::mjpeg;
    case V4L2_PIX_FMT_YUYV:
      return PixelLayout::yuyv;
    case V4L2_PIX_FMT_GREY:
      return PixelLayout::mono8;
    case V4L2_PIX_FMT_SRGGB8:
      return PixelLayout::bayer_rggb8;
    case V4L2_PIX_FMT_SGRBG8:
      return PixelLayout::bayer_grbg8;
    case V4L2_PIX_FMT_SGBRG8:
      return PixelLayout::bayer_gbrg8;
    case V4L2_PIX_FMT_SBGGR8:
      return PixelLayout::bayer_bggr8;
    default:
      return std::nullopt;
  }
}

V4l2Choice choose_v4l2_mode(const std::vector<V4l2Mode>& offered, const CameraSettings& settings,
                            const std::string& device) {
  std::vector<std::uint32_t> formats;
  if (!settings.pixel_format.empty()) {
    const std::optional<std::uint32_t> asked = fourcc_of(settings.pixel_format);
    if (!asked || !layout_of_fourcc(*asked)) {
      throw Error(Errc::unsupported,
                  "swh does not record the pixel format " + settings.pixel_format,
                  ErrorPosition::of(device), "give MJPG, YUYV, GREY or an 8-bit Bayer format");
    }
    formats = {*asked};
  } else {
    formats = {V4L2_PIX_FMT_MJPEG, V4L2_PIX_FMT_JPEG, V4L2_PIX_FMT_YUYV, V4L2_PIX_FMT_GREY};
  }
  for (std::uint32_t format : formats) {
    const V4l2Mode* best = nullptr;
    for (const V4l2Mode& m : offered) {
      if (m.fourcc != format) continue;
      if (settings.width > 0 && m.width != settings.width) continue;
      if (settings.height > 0 && m.height != settings.height) continue;
      if (settings.fps > 0 && !m.fps.empty() &&
          std::none_of(m.fps.begin(), m.fps.end(),
                       [&](double f) { return std::abs(f - settings.fps) < 0.01; }))
        continue;
      if (!best || std::int64_t{m.width} * m.height > std::int64_t{best->width} * best->height)
        best = &m;
    }
    if (!best) continue;
    V4l2Choice choice{*best, settings.fps};
    if (choice.fps <= 0 && !best->fps.empty())
      choice.fps = *std::max_element(best->fps.begin(), best->fps.end());
    return choice;
  }
  std::string asked = settings.pixel_format.empty() ? "MJPG, YUYV or GREY" : settings.pixel_format;
  if (settings.width > 0 || settings.height > 0)
    asked += " at " + std::to_string(settings.width) + "x" + std::to_string(settings.height);
  if (settings.fps > 0) asked += " and " + std::to_string(settings.fps) + " fps";
  throw Error(Errc::unsupported, "the device offers no " + asked, ErrorPosition::of(device),
              "it offers " + mode_list(offered));
}

std::int64_t measure_real_minus_monotonic_ns() {
  std::int64_t best_gap = INT64_MAX, offset = 0;
  for (int i = 0; i < 8; ++i) {
    timespec before{}, real{}, after{};
    clock_gettime(CLOCK_MONOTONIC, &before);
    clock_gettime(CLOCK_REALTIME, &real);
    clock_gettime(CLOCK_MONOTONIC, &after);
    const std::int64_t gap = ns_of(after) - ns_of(before);
    if (gap < best_gap) {
      best_gap = gap;
      offset = ns_of(real) - (ns_of(before) + gap / 2);
    }
  }
  return offset;
}

V4l2Stamp v4l2_stamp(const v4l2_buffer& buffer, std::int64_t real_minus_monotonic_ns, double fps) {
  V4l2Stamp stamp;
  const std::int64_t t = std::int64_t{buffer.timestamp.tv_sec} * 1'000'000'000 +
                         std::int64_t{buffer.timestamp.tv_usec} * 1000;
  const bool monotonic =
      (buffer.flags & V4L2_BUF_FLAG_TIMESTAMP_MASK) == V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC;
  stamp.host_ns = monotonic ? t + real_minus_monotonic_ns : t;
  if ((buffer.flags & V4L2_BUF_FLAG_TSTAMP_SRC_MASK) == V4L2_BUF_FLAG_TSTAMP_SRC_EOF && fps > 0)
    stamp.host_ns -= std::llround(1e9 / fps);
  if (buffer.flags & V4L2_BUF_FLAG_TIMECODE) {
    char text[16];
    std::snprintf(text, sizeof text, "%02u:%02u:%02u:%02u", buffer.timecode.hours,
                  buffer.timecode.minutes, buffer.timecode.seconds, buffer.timecode.frames);
    stamp.timecode = text;
  }
  return stamp;
}

namespace {

class V4l2Source final : public FrameSource {
 public:
  V4l2Source(std::string path, int fd) : path_(std::move(path)), fd_(fd) {}
  ~V4l2Source() override {
    stop();
    for (const Mapping& m : mappings_) ::munmap(m.data, m.length);
    ::close(fd_);
  }

  void configure(const CameraSettings& settings) {
    v4l2_capability caps{};
    if (xioctl(fd_, VIDIOC_QUERYCAP, &caps) != 0) fail("is not a V4L2 device");
    const std::uint32_t c =
        (caps.capabilities & V4L2_CAP_DEVICE_CAPS) ? caps.device_caps : caps.capabilities;
    if (!(c & V4L2_CAP_VIDEO_CAPTURE) || !(c & V4L2_CAP_STREAMING))
      fail("is not a video capture device that streams", Errc::unsupported, 0);
    description_ = std::string(reinterpret_cast<const char*>(caps.card)) + " at " + path_;
    const V4l2Choice choice = choose_v4l2_mode(modes(), settings, path_);
    v4l2_format format{};
    format.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    format.fmt.pix.width = static_cast<std::uint32_t>(choice.mode.width);
    format.fmt.pix.height = static_cast<std::uint32_t>(choice.mode.height);
    format.fmt.pix.pixelformat = choice.mode.fourcc;
    format.fmt.pix.field = V4L2_FIELD_NONE;
    if (xioctl(fd_, VIDIOC_S_FMT, &format) != 0) fail("refuses the format it offered");
    width_ = static_cast<int>(format.fmt.pix.width);
    height_ = static_cast<int>(format.fmt.pix.height);
    layout_ = layout_of_fourcc(format.fmt.pix.pixelformat).value_or(PixelLayout::mjpeg);
    v4l2_streamparm parm{};
    parm.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    if (choice.fps > 0) {
      parm.parm.capture.timeperframe = {1000,
                                        static_cast<std::uint32_t>(std::lround(choice.fps * 1000))};
      xioctl(fd_, VIDIOC_S_PARM, &parm);
    }
    if (xioctl(fd_, VIDIOC_G_PARM, &parm) == 0 && parm.parm.capture.timeperframe.numerator > 0) {
      fps_ = static_cast<double>(parm.parm.capture.timeperframe.denominator) /
             parm.parm.capture.timeperframe.numerator;
    } else {
      fps_ = choice.fps > 0 ? choice.fps : 30;
    }
    v4l2_requestbuffers request{};
    request.count = 8;
    request.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    request.memory = V4L2_MEMORY_MMAP;
    if (xioctl(fd_, VIDIOC_REQBUFS, &request) != 0 || request.count < 2)
      fail("gives no streaming buffers");
    for (std::uint32_t i = 0; i < request.count; ++i) {
      v4l2_buffer b{};
      b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
      b.memory = V4L2_MEMORY_MMAP;
      b.index = i;
      if (xioctl(fd_, VIDIOC_QUERYBUF, &b) != 0) fail("does not describe its buffers");
      void* data = ::mmap(nullptr, b.length, PROT_READ | PROT_WRITE, MAP_SHARED, fd_, b.m.offset);
      if (data == MAP_FAILED) fail("cannot map its buffers");
      mappings_.push_back({data, b.length});
    }
    real_minus_monotonic_ns_ = measure_real_minus_monotonic_ns();
  }

  std::string description() const override { return description_; }
  ClockSource clock() const override { return ClockSource::driver; }
  double fps() const override { return fps_; }
  int width() const override { return width_; }
  int height() const override { return height_; }
  PixelLayout layout() const override { return layout_; }

  void start() override {
    for (std::uint32_t i = 0; i < mappings_.size(); ++i) queue(i);
    int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    if (xioctl(fd_, VIDIOC_STREAMON, &type) != 0) fail("does not start streaming");
    streaming_ = true;
  }

  std::optional<CapturedFrame> next(std::chrono::milliseconds timeout) override {
    if (held_) {
      queue(*held_);
      held_.reset();
    }
    pollfd p{fd_, POLLIN, 0};
    const int ready = ::poll(&p, 1, static_cast<int>(timeout.count()));
    if (ready == 0) return std::nullopt;
    if (ready < 0) fail("is gone");
    if (p.revents & (POLLERR | POLLHUP | POLLNVAL)) fail("is gone", Errc::io_error, 0);
    v4l2_buffer b{};
    b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    b.memory = V4L2_MEMORY_MMAP;
    if (xioctl(fd_, VIDIOC_DQBUF, &b) != 0) {
      if (errno == EAGAIN) return std::nullopt;
      fail("stopped delivering frames");
    }
    held_ = b.index;
    CapturedFrame f;
    f.frame_id = b.sequence + 1;
    const V4l2Stamp stamp = v4l2_stamp(b, real_minus_monotonic_ns_, fps_);
    f.host_ns = stamp.host_ns;
    f.complete = !(b.flags & V4L2_BUF_FLAG_ERROR);
    if (f.complete)
      ++completed_;
    else
      ++failures_;
    f.width = width_;
    f.height = height_;
    f.layout = layout_;
    f.data = {static_cast<const std::uint8_t*>(mappings_[b.index].data), b.bytesused};
    return f;
  }

  void stop() override {
    if (!streaming_) return;
    int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    xioctl(fd_, VIDIOC_STREAMOFF, &type);
    streaming_ = false;
    held_.reset();
  }

  SourceStatistics statistics() const override {
    SourceStatistics s;
    s.completed = completed_;
    s.failures = failures_;
    return s;
  }

 private:
  struct Mapping {
    void* data;
    std::size_t length;
  };

  // `error`: the errno of the call that failed; 0 for a failure no call reported.
  [[noreturn]] void fail(const std::string& what, Errc code = Errc::io_error,
                         int error = errno) const {
    throw Error(code,
                "the device " + what + (error ? std::string(": ") + std::strerror(error) : ""),
                ErrorPosition::of(path_), "check the device with v4l2-ctl --all");
  }

  void queue(std::uint32_t index) {
    v4l2_buffer b{};
    b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    b.memory = V4L2_MEMORY_MMAP;
    b.index = index;
    if (xioctl(fd_, VIDIOC_QBUF, &b) != 0) fail("does not take its buffer back");
  }

  std::vector<V4l2Mode> modes() const {
    std::vector<V4l2Mode> out;
    v4l2_fmtdesc desc{};
    desc.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    for (desc.index = 0; xioctl(fd_, VIDIOC_ENUM_FMT, &desc) == 0; ++desc.index) {
      v4l2_frmsizeenum size{};
      size.pixel_format = desc.pixelformat;
      for (size.index = 0; xioctl(fd_, VIDIOC_ENUM_FRAMESIZES, &size) == 0; ++size.index) {
        V4l2Mode m;
        m.fourcc = desc.pixelformat;
        if (size.type == V4L2_FRMSIZE_TYPE_DISCRETE) {
          m.width = static_cast<int>(size.discrete.width);
          m.height = static_cast<int>(size.discrete.height);
        } else {
          m.width = static_cast<int>(size.stepwise.max_width);
          m.height = static_cast<int>(size.stepwise.max_height);
        }
        v4l2_frmivalenum interval{};
        interval.pixel_format = desc.pixelformat;
        interval.width = static_cast<std::uint32_t>(m.width);
        interval.height = static_cast<std::uint32_t>(m.height);
        for (interval.index = 0; xioctl(fd_, VIDIOC_ENUM_FRAMEINTERVALS, &interval) == 0;
             ++interval.index) {
          if (interval.type == V4L2_FRMIVAL_TYPE_DISCRETE && interval.discrete.numerator > 0)
            m.fps.push_back(static_cast<double>(interval.discrete.denominator) /
                            interval.discrete.numerator);
        }
        out.push_back(m);
        if (size.type != V4L2_FRMSIZE_TYPE_DISCRETE) break;
      }
    }
    return out;
  }

  std::string path_, description_;
  int fd_;
  std::vector<Mapping> mappings_;
  std::optional<std::uint32_t> held_;
  PixelLayout layout_ = PixelLayout::mjpeg;
  int width_ = 0, height_ = 0;
  double fps_ = 30;
  std::int64_t real_minus_monotonic_ns_ = 0;
  std::uint64_t completed_ = 0, failures_ = 0;
  bool streaming_ = false;
};

}  // namespace

std::unique_ptr<FrameSource> open_v4l2_device(const std::string& path,
                                              const CameraSettings& settings) {
  if (!std::filesystem::exists(path)) {
    throw Error(Errc::not_found, "no such video device", ErrorPosition::of(path),
                "list the devices with v4l2-ctl --list-devices");
  }
  const int fd = ::open(path.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    throw Error(Errc::io_error, std::string("cannot open the device: ") + std::strerror(errno),
                ErrorPosition::of(path), "check that swh may use it (the video group)");
  }
  auto source = std::make_unique<V4l2Source>(path, fd);
  source->configure(settings);
  return source;
}

}  // namespace swh::capture
