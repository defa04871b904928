#include "render/png.hpp"

#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "export/route_export.hpp"

extern char** environ;

namespace render {

void svg_file_to_png(const std::string& svg_path, const std::string& png_path, const PngOptions& options) {
  if (svg_path.empty() || png_path.empty()) {
    throw std::runtime_error("PNG: empty file name");
  }
  if (options.width_px < 0 || options.width_px > 20000) {
    throw std::runtime_error("PNG: width must be 0..20000 px");
  }
  std::vector<std::string> args = {options.tool, "--format", "png", "--output", png_path};
  if (options.width_px > 0) {
    args.emplace_back("--width");
    args.push_back(std::to_string(options.width_px));
    args.emplace_back("--keep-aspect-ratio");
  }
  if (!options.background.empty()) {
    args.emplace_back("--background-color");
    args.push_back(options.background);
  }
  args.push_back(svg_path);
  std::vector<char*> argv;
  argv.reserve(args.size() + 1);
  for (std::string& a : args) {
    argv.push_back(a.data());
  }
  argv.push_back(nullptr);

  std::remove(png_path.c_str());  // so a stale file cannot pass for the result
  // The tool's stderr goes into a pipe so its complaint ends up in our message.
  int err_pipe[2] = {-1, -1};
  if (::pipe(err_pipe) != 0) {
    throw std::runtime_error(std::string("PNG: pipe: ") + std::strerror(errno));
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, err_pipe[1], 2);
  posix_spawn_file_actions_addclose(&actions, err_pipe[0]);
  posix_spawn_file_actions_addclose(&actions, err_pipe[1]);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, options.tool.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(err_pipe[1]);
  std::string tool_err;
  if (rc == 0) {
    char buf[512];
    for (;;) {  // until the child closes its end (EOF); keep the first 2 KB
      const ssize_t n = ::read(err_pipe[0], buf, sizeof buf);
      if (n > 0) {
        if (tool_err.size() < 2048) {
          tool_err.append(buf, static_cast<std::size_t>(n));
        }
      } else if (n == 0 || errno != EINTR) {
        break;
      }
    }
  }
  ::close(err_pipe[0]);
  while (!tool_err.empty() && (tool_err.back() == '\n' || tool_err.back() == '\r')) {
    tool_err.pop_back();
  }
  if (const auto nl = tool_err.find('\n'); nl != std::string::npos) {
    tool_err.resize(nl);  // first line is enough
  }
  if (rc != 0) {
    if (rc == ENOENT) {
      throw std::runtime_error(std::string("PNG: '") + options.tool +
                               "' not found; install the Debian package librsvg2-bin (apt-get install librsvg2-bin)");
    }
    throw std::runtime_error(std::string("PNG: cannot run '") + options.tool + "': " + std::strerror(rc));
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      throw std::runtime_error(std::string("PNG: waiting for rsvg-convert failed: ") + std::strerror(errno));
    }
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 127) {
    // posix_spawnp may report a missing program through the child's exit status.
    throw std::runtime_error(std::string("PNG: '") + options.tool +
                             "' not found; install the Debian package librsvg2-bin (apt-get install librsvg2-bin)");
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw std::runtime_error(std::string("PNG: '") + options.tool + "' failed converting '" + svg_path +
                             "' (exit status " + std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")" +
                             (tool_err.empty() ? std::string() : ": " + tool_err));
  }
  struct stat st {};
  if (stat(png_path.c_str(), &st) != 0 || st.st_size == 0) {
    throw std::runtime_error(std::string("PNG: '") + options.tool + "' wrote no output to '" + png_path + "'");
  }
}

void svg_text_to_png(const std::string& svg_text, const std::string& png_path, const PngOptions& options) {
  const std::string tmp = png_path + ".src.svg";
  uavexport::write_text_file(tmp, svg_text);
  try {
    svg_file_to_png(tmp, png_path, options);
  } catch (...) {
    std::remove(tmp.c_str());
    throw;
  }
  std::remove(tmp.c_str());
}

void write_svg_and_png(const std::string& svg_text, const std::string& svg_path, const std::string& png_path,
                       const PngOptions& options) {
  if (svg_path.empty()) {
    if (!png_path.empty()) {
      svg_text_to_png(svg_text, png_path, options);
    }
    return;
  }
  uavexport::write_text_file(svg_path, svg_text);
  if (!png_path.empty()) {
    svg_file_to_png(svg_path, png_path, options);
  }
}

}  // namespace render
