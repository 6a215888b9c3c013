#include "guarded_occt.h"

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <BRepTools.hxx>
#include <BRep_Builder.hxx>
#include <ShapeBuild_ReShape.hxx>
#include <ShapeFix_Shape.hxx>
#include <Standard_Failure.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <cerrno>
#include <cmath>
#include <sstream>

#include "c2c/core/deadline.h"

namespace c2c::occt {

namespace {

// The child's answer: "<pairs>\n" then "<result face> <input face>" per line, then the BREP.
std::string images_to_text(const Images& r) {
  TopTools_IndexedMapOfShape result_faces;
  TopExp::MapShapes(r.shape, TopAbs_FACE, result_faces);
  std::vector<std::pair<int, int>> pairs;
  for (const auto& [face, k] : r.images)
    if (const int i = result_faces.FindIndex(face); i > 0) pairs.emplace_back(i, k);
  std::ostringstream out;
  out << pairs.size() << "\n";
  for (const auto& [i, k] : pairs) out << i << " " << k << "\n";
  BRepTools::Write(r.shape, out);
  return out.str();
}

std::optional<Images> images_from_text(const std::string& text, std::size_t n_faces,
                                       const std::string& what, std::string& why) {
  std::istringstream in(text);
  std::size_t count = 0;
  std::vector<std::pair<int, int>> pairs;
  in >> count;
  for (std::size_t i = 0; i < count && in; ++i) {
    int r = 0, k = 0;
    in >> r >> k;
    pairs.emplace_back(r, k);
  }
  Images u;
  BRep_Builder builder;
  try {
    BRepTools::Read(u.shape, in, builder);
  } catch (const Standard_Failure&) {
    u.shape.Nullify();
  }
  if (u.shape.IsNull()) {
    why = what + "'s result could not be read back";
    return std::nullopt;
  }
  TopTools_IndexedMapOfShape result_faces;
  TopExp::MapShapes(u.shape, TopAbs_FACE, result_faces);
  for (const auto& [r, k] : pairs) {
    if (r < 1 || r > result_faces.Extent() || k < 0 || k >= static_cast<int>(n_faces)) {
      why = what + "'s result does not match its face history";
      return std::nullopt;
    }
    u.images.emplace_back(result_faces(r), k);
  }
  return u;
}

Images fix(const TopoDS_Shape& shape, const std::vector<TopoDS_Shape>& faces) {
  ShapeFix_Shape fix(shape);
  fix.Perform();
  Images r{fix.Shape(), {}};
  for (std::size_t k = 0; k < faces.size(); ++k) {
    const TopoDS_Shape now = fix.Context()->Value(faces[k]);
    for (TopExp_Explorer e(now, TopAbs_FACE); e.More(); e.Next())
      r.images.emplace_back(e.Current(), static_cast<int>(k));
  }
  return r;
}

}  // namespace

std::optional<std::string> run_in_child(const std::string& what,
                                        const std::function<std::string()>& fn, double seconds,
                                        std::string& why) {
  int fds[2];
  if (pipe(fds) != 0) {
    why = "no pipe for " + what;
    return std::nullopt;
  }
  const pid_t pid = fork();
  if (pid < 0) {
    close(fds[0]);
    close(fds[1]);
    why = "could not fork " + what;
    return std::nullopt;
  }
  if (pid == 0) {  // the child: run, write, leave without running the parent's exit handlers
    close(fds[0]);
    // A crash ends the child by its signal whatever handlers the host process installed (a
    // sanitizer's, an interpreter's), so that the parent can say what happened.
    for (const int s : {SIGSEGV, SIGBUS, SIGILL, SIGFPE, SIGABRT}) signal(s, SIG_DFL);
    int status = 0;
    std::string text;
    try {
      text = fn();
    } catch (const Standard_Failure& f) {
      status = 1;
      text = f.GetMessageString();
    } catch (const std::exception& e) {
      status = 1;
      text = e.what();
    } catch (...) {
      status = 1;
    }
    for (std::size_t done = 0; done < text.size();) {  // the result, or what the failure said
      const ssize_t n = write(fds[1], text.data() + done, text.size() - done);
      if (n <= 0) {
        status = 2;
        break;
      }
      done += static_cast<std::size_t>(n);
    }
    close(fds[1]);
    _exit(status);
  }
  close(fds[1]);
  std::string text;
  const Deadline deadline = Deadline::after(seconds);
  bool timed_out = false;
  char buf[1 << 16];
  for (;;) {
    const double left = deadline.seconds_left();
    if (left <= 0) {
      timed_out = true;
      break;
    }
    pollfd p{fds[0], POLLIN, 0};
    const int ready = poll(&p, 1, static_cast<int>(std::ceil(left * 1000)));
    if (ready == 0) continue;  // the deadline is checked above
    if (ready < 0) {
      if (errno == EINTR) continue;
      timed_out = true;
      break;
    }
    const ssize_t n = read(fds[0], buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;  // the child closed its end
    text.append(buf, static_cast<std::size_t>(n));
  }
  close(fds[0]);
  if (timed_out) kill(pid, SIGKILL);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (timed_out) {
    std::ostringstream w;
    w << what << " ran past its " << seconds << " s";
    why = w.str();
    return std::nullopt;
  }
  if (WIFSIGNALED(status)) {
    why = what + " crashed (signal " + std::to_string(WTERMSIG(status)) + ")";
    return std::nullopt;
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    why = what + " failed";
    if (WIFEXITED(status) && WEXITSTATUS(status) == 1 && !text.empty()) why += ": " + text;
    return std::nullopt;
  }
  return text;
}

std::optional<Images> run_guarded(const std::string& what, const Operation& op,
                                  const TopoDS_Shape& shape, const std::vector<TopoDS_Shape>& faces,
                                  double seconds, std::string& why) {
  const auto text = run_in_child(
      what, [&] { return images_to_text(op(shape, faces)); }, seconds, why);
  if (!text) return std::nullopt;
  return images_from_text(*text, faces.size(), what, why);
}

std::optional<Images> fix_shape(const TopoDS_Shape& shape, const std::vector<TopoDS_Shape>& faces,
                                double seconds, std::string& why) {
  return run_guarded("ShapeFix_Shape", fix, shape, faces, seconds, why);
}

}  // namespace c2c::occt
