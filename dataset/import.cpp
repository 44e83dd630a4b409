// ImportForeign: a foreign robomimic-layout file, read in a child process, rewritten sealed.
#include <csignal>
#include <sys/wait.h>

#include "dataset/h5_util.h"

namespace pg::dataset {
using namespace internal;
void ImportForeign(const std::string& in, const std::string& out, double timeout_s) {
  struct stat st;
  if (::stat(in.c_str(), &st) != 0) Fail(in, std::string("cannot open: ") + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) Fail(in, "not a regular file");
  int fds[2];
  if (::pipe(fds) != 0) Fail(in, std::string("cannot import: pipe: ") + std::strerror(errno));
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    Fail(in, std::string("cannot import: fork: ") + std::strerror(errno));
  }
  if (pid == 0) {
    // The child: any crash or hang of HDF5 ends here. One message line goes back through the pipe.
    ::close(fds[0]);
    ::alarm(static_cast<unsigned>(std::max(1.0, std::min(timeout_s, 1e6))));
    std::string msg;
    int code = 0;
    try {
      const DatasetReader r(in, true);
      std::vector<Episode> eps;
      for (const auto& n : r.episode_names()) eps.push_back(r.Read(n));
      WriteDataset(out, r.info(), eps, r.masks());
    } catch (const std::exception& e) {
      msg = e.what();
      code = 2;
    }
    size_t done = 0;
    while (done < msg.size()) {
      const ssize_t n = ::write(fds[1], msg.data() + done, msg.size() - done);
      if (n <= 0) break;
      done += static_cast<size_t>(n);
    }
    ::_exit(code);
  }
  ::close(fds[1]);
  std::string msg;
  char buf[4096];
  ssize_t n;
  while ((n = ::read(fds[0], buf, sizeof buf)) != 0) {
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) break;
    msg.append(buf, static_cast<size_t>(n));
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFSIGNALED(status)) {
    ::unlink((out + ".tmp." + std::to_string(pid)).c_str());  // the child's temporary (TempNameFor in the child)
    const int sig = WTERMSIG(status);
    if (sig == SIGALRM)
      Fail(in, "HDF5 did not finish reading it within " + std::to_string(static_cast<long>(timeout_s)) +
                   " s (damaged files can make HDF5 loop); nothing written to " + out);
    Fail(in, std::string("HDF5 crashed reading it (signal ") + std::to_string(sig) + ", " + strsignal(sig) +
                 "): the file is damaged; nothing written to " + out);
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    if (msg.empty()) msg = in + ": import failed (exit status " + std::to_string(WEXITSTATUS(status)) + ")";
    throw Error(msg);
  }
}

}  // namespace pg::dataset
