#include "render/video_writer.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "core/error.h"
#include "core/file_util.h"
#include "core/format.h"
#include "core/subprocess.h"

extern char** environ;

namespace gesture::render {
namespace {

std::string LogTail(const std::string& log_path) {
  std::string log;
  try {
    log = ReadFile(log_path);
  } catch (const Error&) {
    return "(no ffmpeg log)";
  }
  while (!log.empty() && (log.back() == '\n' || log.back() == '\r' || log.back() == ' ')) log.pop_back();
  if (log.empty()) return "(ffmpeg wrote no log)";
  if (log.size() > 1500) log = "..." + log.substr(log.size() - 1500);
  return log;
}

// "exited with status 1", "was killed by signal 9": how the encoder ended, from waitpid's status.
std::string DescribeExit(int status) {
  if (WIFEXITED(status)) return "exited with status " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return "was killed by signal " + std::to_string(WTERMSIG(status));
  return "ended with wait status " + std::to_string(status);
}

// The encoder's end once it stopped reading: a closed pipe means it is exiting, so wait for that a little
// (WNOWAIT: Finish or Abort still reap it). "" when it is still running.
std::string EncoderEnd(pid_t child) {
  if (child <= 0) return "";
  for (int attempt = 0; attempt < 200; ++attempt) {
    siginfo_t info{};
    if (waitid(P_PID, static_cast<id_t>(child), &info, WEXITED | WNOHANG | WNOWAIT) != 0) return "";
    if (info.si_pid == child) {
      if (info.si_code == CLD_EXITED) return "ffmpeg exited with status " + std::to_string(info.si_status);
      return "ffmpeg was killed by signal " + std::to_string(info.si_status);
    }
    usleep(10000);
  }
  return "ffmpeg is still running";
}

// A log file outside the output folder: when that folder's disk is full, ffmpeg's reason must still be kept.
std::string CreateLogFile() {
  std::string path = (std::filesystem::temp_directory_path() / "gesture-ffmpeg-XXXXXX.log").string();
  const int fd = mkstemps(path.data(), 4);
  if (fd < 0) throw Error("video.start", std::string("cannot create ffmpeg's log file: ") + std::strerror(errno));
  close(fd);
  return path;
}

}  // namespace

VideoWriter::VideoWriter(VideoParams params) : params_(std::move(params)) {
  if (params_.width <= 0 || params_.height <= 0 || params_.width % 2 != 0 || params_.height % 2 != 0) {
    throw Error("video.frame_size",
                "video size must be positive and even (yuv420p), got " + std::to_string(params_.width) + "x" +
                    std::to_string(params_.height),
                {.file = params_.path});
  }
  if (!ProgramExists(params_.ffmpeg)) {
    throw Error("video.ffmpeg_missing", "'" + params_.ffmpeg + "' not found in PATH (install the ffmpeg package)");
  }
  // A dead ffmpeg must surface as a write error, not kill this process.
  signal(SIGPIPE, SIG_IGN);
  temp_path_ = TempPathFor(params_.path);
  log_path_ = CreateLogFile();

  std::vector<std::string> argv = {params_.ffmpeg, "-nostdin",
                                   "-hide_banner", "-loglevel",
                                   "error",        "-y",
                                   "-f",           "rawvideo",
                                   "-pix_fmt",     "rgb24",
                                   "-s",           std::to_string(params_.width) + "x" + std::to_string(params_.height),
                                   "-framerate",   FormatNumber(params_.fps),
                                   "-i",           "pipe:0"};
  if (!params_.audio_path.empty()) {
    argv.insert(argv.end(), {"-i", params_.audio_path});
  }
  argv.insert(argv.end(), {"-map", "0:v:0"});
  if (!params_.audio_path.empty()) argv.insert(argv.end(), {"-map", "1:a:0", "-c:a", "aac", "-b:a", "128k"});
  argv.insert(argv.end(), {"-c:v", "libx264", "-preset", params_.preset, "-crf", std::to_string(params_.crf)});
  if (params_.threads > 0) argv.insert(argv.end(), {"-threads", std::to_string(params_.threads)});
  argv.insert(argv.end(), {"-pix_fmt", "yuv420p", "-movflags", "+faststart", "-f", "mp4", temp_path_});

  int fds[2];
  if (pipe(fds) != 0) {
    const int err = errno;
    std::remove(log_path_.c_str());
    throw Error("video.start", std::string("pipe failed: ") + std::strerror(err));
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[0], STDIN_FILENO);
  posix_spawn_file_actions_addclose(&actions, fds[1]);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  std::vector<char*> args;
  for (auto& a : argv) args.push_back(a.data());
  args.push_back(nullptr);
  // ffmpeg gets its own process group, so a Ctrl-C at the terminal reaches only us: we stop it (Abort) and
  // remove its temporary, instead of ffmpeg finishing a partial file on its own.
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attributes, 0);
  const int spawn_error = posix_spawnp(&child_, args[0], &actions, &attributes, args.data(), environ);
  posix_spawnattr_destroy(&attributes);
  posix_spawn_file_actions_destroy(&actions);
  close(fds[0]);
  if (spawn_error != 0) {
    close(fds[1]);
    child_ = -1;
    std::remove(log_path_.c_str());
    throw Error("video.start", std::string("cannot start ffmpeg: ") + std::strerror(spawn_error));
  }
  fcntl(fds[1], F_SETFD, FD_CLOEXEC);
  fd_ = fds[1];
  if (params_.queue_frames > 0) {
    queue_ = std::make_unique<FrameQueue>(params_.queue_frames, [this](const image::Image& frame) { Write(frame); });
  }
}

VideoWriter::~VideoWriter() { Abort(); }

void VideoWriter::Abort() {
  // ffmpeg goes first: a writer thread blocked on the full pipe then fails with EPIPE and can be joined.
  if (child_ > 0) kill(child_, SIGTERM);
  queue_.reset();
  if (fd_ >= 0) {
    close(fd_);
    fd_ = -1;
  }
  if (child_ > 0) {
    waitpid(child_, nullptr, 0);
    child_ = -1;
  }
  if (!temp_path_.empty()) std::remove(temp_path_.c_str());
  if (!log_path_.empty()) std::remove(log_path_.c_str());
}

void VideoWriter::Write(const image::Image& frame) {
  const uint8_t* data = frame.rgb.data();
  size_t left = frame.rgb.size();
  while (left > 0) {
    const ssize_t n = fd_ >= 0 ? ::write(fd_, data, left) : -1;
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      // The reason is ffmpeg's (a full disk, a bad output path): how it ended and its last words; the pipe's
      // errno (EPIPE) names only the symptom.
      const std::string pipe_error = n < 0 ? std::strerror(errno) : "no progress";
      const std::string end = EncoderEnd(child_);
      throw Error("video.write",
                  "ffmpeg stopped accepting frames (" + (end.empty() ? "" : end + "; ") +
                      "writing a frame to it: " + pipe_error + "): " + LogTail(log_path_),
                  {.file = params_.path});
    }
    data += n;
    left -= static_cast<size_t>(n);
  }
}

void VideoWriter::AddFrame(const image::Image& frame) { AddFrame(image::Image(frame)); }

void VideoWriter::AddFrame(image::Image&& frame) {
  if (frame.width != params_.width || frame.height != params_.height) {
    throw Error("video.frame_size",
                "frame is " + std::to_string(frame.width) + "x" + std::to_string(frame.height) + ", video is " +
                    std::to_string(params_.width) + "x" + std::to_string(params_.height),
                {.file = params_.path});
  }
  if (fd_ < 0) throw Error("video.write", "video already finished or aborted", {.file = params_.path});
  try {
    if (queue_) {
      queue_->Push(std::move(frame));
    } else {
      const auto start = std::chrono::steady_clock::now();
      Write(frame);
      sync_wait_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }
  } catch (...) {
    Abort();
    throw;
  }
  ++frames_;
}

double VideoWriter::wait_seconds() const { return sync_wait_s_ + (queue_ ? queue_->push_wait_seconds() : 0.0); }

void VideoWriter::Finish() {
  if (fd_ < 0) throw Error("video.encode", "video already finished or aborted", {.file = params_.path});
  const auto start = std::chrono::steady_clock::now();
  if (queue_) {
    try {
      queue_->Close();
    } catch (...) {
      Abort();
      throw;
    }
  }
  close(fd_);
  fd_ = -1;
  int status = 0;
  struct rusage usage {};
  wait4(child_, &status, 0, &usage);
  child_ = -1;
  encoder_cpu_s_ = static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
                   1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
  sync_wait_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    const std::string tail = LogTail(log_path_);
    Abort();
    throw Error("video.encode", "ffmpeg failed (it " + DescribeExit(status) + "): " + tail, {.file = params_.path});
  }
  std::remove(log_path_.c_str());
  log_path_.clear();
  CommitTempFile(temp_path_, params_.path);
  temp_path_.clear();
}

VideoInfo ProbeVideo(const std::string& path) {
  const ProcessResult probe = RunProcess({"ffprobe", "-v", "error", "-count_frames", "-show_entries",
                                          "stream=codec_type,codec_name,width,height,pix_fmt,nb_read_frames:"
                                          "format=duration",
                                          "-of", "json", path});
  if (probe.exit_code != 0) throw Error("video.probe", "ffprobe could not read the file", {.file = path});
  VideoInfo info;
  try {
    const auto json = nlohmann::json::parse(probe.output);
    info.duration_s = std::stod(json.at("format").at("duration").get<std::string>());
    for (const auto& stream : json.at("streams")) {
      const std::string type = stream.value("codec_type", "");
      if (type == "video" && info.video_codec.empty()) {
        info.video_codec = stream.value("codec_name", "");
        info.width = stream.value("width", 0);
        info.height = stream.value("height", 0);
        info.pixel_format = stream.value("pix_fmt", "");
        info.frames = std::stoi(stream.value("nb_read_frames", "0"));
      } else if (type == "audio") {
        info.has_audio = true;
        info.audio_codec = stream.value("codec_name", "");
      }
    }
  } catch (const std::exception& e) {
    throw Error("video.probe", std::string("unexpected ffprobe output: ") + e.what(), {.file = path});
  }
  return info;
}

}  // namespace gesture::render
