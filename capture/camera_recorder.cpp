#include "capture/camera_recorder.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <optional>

#include "capture/camera_clock.hpp"
#include "capture/frame_sidecar.hpp"
#include "formats/camera_file_writer.hpp"
#include "swh/error.hpp"

namespace swh::capture {
namespace {

using Clock = std::chrono::steady_clock;

// The per-frame sidecar as a file appended a line at a time.
class SidecarFile {
 public:
  explicit SidecarFile(const std::string& path) : path_(path) {
    fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd_ < 0) fail("cannot create the frames file");
  }
  ~SidecarFile() {
    if (fd_ >= 0) ::close(fd_);
  }
  SidecarFile(const SidecarFile&) = delete;
  SidecarFile& operator=(const SidecarFile&) = delete;

  void append(const std::string& text) {
    for (std::size_t done = 0; done < text.size();) {
      const ssize_t n = ::write(fd_, text.data() + done, text.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) fail("cannot write the frames file");
      done += static_cast<std::size_t>(n);
    }
  }
  void sync() {
    if (::fdatasync(fd_) != 0) fail("cannot flush the frames file to disk");
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw Error(Errc::io_error, what + ": " + std::strerror(errno), ErrorPosition::of(path_),
                errno == ENOSPC ? "the disk is full: free space on it" : "check the disk");
  }
  std::string path_;
  int fd_ = -1;
};

formats::CameraPixels pixels_of(PixelLayout layout) {
  switch (layout) {
    case PixelLayout::mjpeg:
      return formats::CameraPixels::mjpeg;
    case PixelLayout::yuyv:
      return formats::CameraPixels::yuyv422;
    default:
      return formats::CameraPixels::gray8;
  }
}

const char* bayer_pattern(PixelLayout layout) {
  switch (layout) {
    case PixelLayout::bayer_rggb8:
      return "RGGB";
    case PixelLayout::bayer_grbg8:
      return "GRBG";
    case PixelLayout::bayer_gbrg8:
      return "GBRG";
    case PixelLayout::bayer_bggr8:
      return "BGGR";
    default:
      return "";
  }
}

// How a part of the recording ended.
enum class PartEnd { stopped, camera_gone, clock_restarted };

// A failure of the disk, as opposed to one of the camera: it ends the recording.
struct DiskFailure {
  std::string message;
};

}  // namespace

CameraRecorder::CameraRecorder(Opener open, RecorderOptions options)
    : open_(std::move(open)), options_(std::move(options)) {}

CameraRecorder::~CameraRecorder() {
  stop();
}

void CameraRecorder::start() {
  stopping_ = false;
  {
    std::lock_guard lock(mutex_);
    status_.recording = true;
  }
  thread_ = std::thread([this] {
    try {
      run();
    } catch (const std::exception& e) {
      // Nothing may escape a thread; whatever it was ends this camera's recording, said.
      std::lock_guard lock(mutex_);
      status_.error = std::string("the recorder failed: ") + e.what();
      status_.recording = false;
    }
  });
}

void CameraRecorder::stop() {
  stopping_ = true;
  if (thread_.joinable()) thread_.join();
}

RecorderStatus CameraRecorder::status() const {
  std::lock_guard lock(mutex_);
  return status_;
}

void CameraRecorder::run() {
  int part = 1;
  std::unique_ptr<FrameSource> source;
  auto waited_out = [&](std::chrono::milliseconds pause) {
    for (const auto until = Clock::now() + pause; Clock::now() < until && !stopping_;)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    return !stopping_;
  };
  while (!stopping_) {
    if (!source) {
      try {
        source = open_();
        std::lock_guard lock(mutex_);
        status_.camera = source->description();
      } catch (const Error& e) {
        {
          std::lock_guard lock(mutex_);
          if (part == 1 && status_.files.empty()) status_.error = e.what();
        }
        if (!waited_out(options_.reopen_every)) break;
        continue;
      }
    }
    PartEnd end = PartEnd::stopped;
    try {
      record_from(*source, part);
      end = stopping_ ? PartEnd::stopped : PartEnd::camera_gone;
    } catch (const DiskFailure& failure) {
      std::lock_guard lock(mutex_);
      status_.error = failure.message;
      status_.disk_failed = true;
      break;
    } catch (const Error& e) {
      // The camera failed (gone for good, or its clock went back): a new part when it returns.
      end = e.code() == Errc::invalid_argument ? PartEnd::clock_restarted : PartEnd::camera_gone;
    }
    if (end == PartEnd::stopped) break;
    {
      std::lock_guard lock(mutex_);
      status_.camera_lost = true;
    }
    if (end == PartEnd::camera_gone) {
      source.reset();
      if (!waited_out(options_.reopen_every)) break;
    }
  }
  std::lock_guard lock(mutex_);
  status_.recording = false;
}

void CameraRecorder::record_from(FrameSource& source, int& part) {
  // A part already there (a recorder killed mid-take and started again) is kept: the next free
  // part is written.
  std::string stem;
  for (;; ++part) {
    stem = (std::filesystem::path(options_.folder) /
            (options_.name + (part > 1 ? "_part" + std::to_string(part) : "")))
               .string();
    std::error_code ec;
    if (!std::filesystem::exists(stem + ".mkv", ec) &&
        !std::filesystem::exists(stem + ".frames.csv", ec))
      break;
  }
  const std::string video = stem + ".mkv";
  std::optional<SidecarFile> sidecar;
  std::optional<formats::CameraFileWriter> writer;
  auto on_disk = [&](auto&& work) {
    try {
      work();
    } catch (const Error& e) {
      throw DiskFailure{e.what()};
    }
  };
  FrameSidecar header;
  header.camera = source.description();
  header.clock = source.clock();
  header.nominal_fps = source.fps();
  header.session_rate = options_.session_rate;
  on_disk([&] { sidecar.emplace(stem + ".frames.csv"); });
  CameraClock clock(source.clock(), source.fps());
  CameraClockFit fit;
  std::int64_t first_real_ns = 0;
  std::uint64_t last_id = 0;
  auto last_frame = Clock::now(), window_start = Clock::now();
  std::uint64_t window_frames = 0, window_start_bytes = 0;
  const std::uint64_t earlier_parts_bytes = status().bytes_written;
  auto finish = [&] {
    source.stop();
    on_disk([&] {
      if (writer) {
        writer->finish();
        sidecar->sync();
      } else {
        // Not one frame came: nothing of this part stays.
        sidecar.reset();
        std::error_code ignored;
        std::filesystem::remove(stem + ".frames.csv", ignored);
      }
    });
  };

  source.start();
  while (!stopping_) {
    std::optional<CapturedFrame> frame;
    try {
      frame = source.next(std::chrono::milliseconds(200));
    } catch (const Error&) {
      finish();
      throw;
    }
    const auto now = Clock::now();
    if (!frame) {
      if (now - last_frame > (writer ? options_.gone_after : options_.first_frame_within)) {
        finish();
        return;
      }
      continue;
    }
    last_frame = now;
    const ClockSample sample{frame->frame_id, frame->device_ns, frame->host_ns};
    // An incomplete frame came late (after its packets' timeout), perhaps with a camera time its
    // number implied: it is placed by the clock but does not shape it.
    if (frame->complete && (sample.device_ns || source.clock() != ClockSource::camera)) {
      try {
        clock.add(sample);
      } catch (const Error&) {
        finish();
        throw;
      }
      // Refitted as the take goes on: every frame at first, then once a second.
      if (clock.size() <= 30 || clock.size() % static_cast<std::size_t>(source.fps() + 1) == 0)
        fit = clock.fit();
    }
    const std::int64_t real_ns = clock.size() == 0 ? frame->host_ns : fit.real_time_ns(sample);
    FrameRecord record;
    record.frame_id = frame->frame_id;
    record.device_ns = frame->device_ns;
    record.host_ns = frame->host_ns;
    if (!writer) {
      // The zone of the take's first frame holds for the take, across a change of summer time.
      // Written at the first frame, whole or not: a take whose every frame lost packets still
      // has its frames file.
      header.utc_offset_s = local_utc_offset_s(real_ns);
      on_disk([&] { sidecar->append(sidecar_header(header)); });
    }
    record.time_of_day_s = time_of_day_s(real_ns, header.utc_offset_s);
    record.timecode = timecode_at(record.time_of_day_s, options_.session_rate).to_string();
    record.lost_before = last_id && frame->frame_id > last_id ? frame->frame_id - last_id - 1 : 0;
    record.incomplete = !frame->complete;
    last_id = frame->frame_id;
    on_disk([&] {
      if (!writer) {
        formats::CameraFileOptions o;
        o.width = frame->width;
        o.height = frame->height;
        o.pixels = pixels_of(frame->layout);
        o.fps = source.fps();
        o.bayer_pattern = bayer_pattern(frame->layout);
        o.timecode = record.timecode;
        o.camera = header.camera;
        writer.emplace(formats::CameraFileWriter::open(video, o));
        first_real_ns = real_ns;
        std::lock_guard lock(mutex_);
        status_.files.push_back(video);
      }
      writer->write(frame->data, real_ns - first_real_ns);
      sidecar->append(sidecar_line(record));
    });
    ++window_frames;
    const bool second_passed = now - window_start >= std::chrono::seconds(1);
    if (second_passed) {
      on_disk([&] {
        writer->sync_to_disk();
        sidecar->sync();
      });
    }
    std::lock_guard lock(mutex_);
    ++status_.frames;
    status_.frames_lost += record.lost_before;
    if (record.incomplete) ++status_.frames_incomplete;
    status_.bytes_written = earlier_parts_bytes + writer->bytes_written();
    if (second_passed) {
      const double seconds = std::chrono::duration<double>(now - window_start).count();
      status_.measured_fps = static_cast<double>(window_frames) / seconds;
      status_.write_bytes_per_s =
          static_cast<double>(writer->bytes_written() - window_start_bytes) / seconds;
      status_.camera_statistics = source.statistics();
      window_frames = 0;
      window_start_bytes = writer->bytes_written();
      window_start = now;
    }
  }
  finish();
  std::lock_guard lock(mutex_);
  status_.camera_statistics = source.statistics();
  if (writer) status_.bytes_written = earlier_parts_bytes + writer->bytes_written();
}

}  // namespace swh::capture
