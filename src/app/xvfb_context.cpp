#include "app/xvfb_context.hpp"

#include <signal.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <thread>

namespace ooze::app {

namespace {

bool exists(const std::string& path) {
  struct stat st {};
  return stat(path.c_str(), &st) == 0;
}

// The first display number with neither a lock file nor a socket.
int free_display() {
  for (int n = 99; n < 400; ++n)
    if (!exists("/tmp/.X" + std::to_string(n) + "-lock") &&
        !exists("/tmp/.X11-unix/X" + std::to_string(n)))
      return n;
  return -1;
}

}  // namespace

std::unique_ptr<XvfbContext> XvfbContext::create(std::string* error) {
  if (std::system("command -v Xvfb > /dev/null 2>&1") != 0) {
    *error = "Xvfb is not installed either (Debian package xvfb)";
    return nullptr;
  }
  const int number = free_display();
  if (number < 0) {
    *error = "no free X display number for Xvfb";
    return nullptr;
  }
  std::unique_ptr<XvfbContext> c(new XvfbContext);
  c->display_ = ":" + std::to_string(number);
  c->server_ = fork();
  if (c->server_ == 0) {
    prctl(PR_SET_PDEATHSIG, SIGTERM);  // dies with us, even if we are killed
    execlp("Xvfb", "Xvfb", c->display_.c_str(), "-screen", "0", "64x64x24", "-nolisten", "tcp",
           static_cast<char*>(nullptr));
    _exit(127);
  }
  if (c->server_ < 0) {
    *error = "cannot start Xvfb";
    return nullptr;
  }
  // Wait (up to 10 s) for the server's socket.
  const std::string socket = "/tmp/.X11-unix/X" + std::to_string(number);
  for (int k = 0; k < 200 && !exists(socket); ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  if (!exists(socket)) {
    *error = "Xvfb did not start on " + c->display_;
    return nullptr;  // the destructor stops it
  }
  setenv("DISPLAY", c->display_.c_str(), 1);
  if (SDL_Init(SDL_INIT_VIDEO) != 0) {
    *error = std::string("SDL on Xvfb: ") + SDL_GetError();
    return nullptr;
  }
  SDL_GL_SetAttribute(SDL_GL_CONTEXT_MAJOR_VERSION, 3);
  SDL_GL_SetAttribute(SDL_GL_CONTEXT_MINOR_VERSION, 3);
  SDL_GL_SetAttribute(SDL_GL_CONTEXT_PROFILE_MASK, SDL_GL_CONTEXT_PROFILE_CORE);
  c->window_ = SDL_CreateWindow("ooze render", 0, 0, 64, 64, SDL_WINDOW_OPENGL | SDL_WINDOW_HIDDEN);
  if (c->window_) c->gl_ = SDL_GL_CreateContext(c->window_);
  if (!c->gl_) {
    *error = std::string("no OpenGL 3.3 core context on Xvfb: ") + SDL_GetError();
    return nullptr;
  }
  SDL_GL_MakeCurrent(c->window_, c->gl_);
  return c;
}

XvfbContext::~XvfbContext() {
  if (gl_) SDL_GL_DeleteContext(gl_);
  if (window_) SDL_DestroyWindow(window_);
  if (window_ || gl_) SDL_Quit();
  if (server_ > 0) {
    kill(server_, SIGTERM);
    waitpid(server_, nullptr, 0);
  }
}

}  // namespace ooze::app
