// SweepTransport over MPI (point-to-point rows to rank 0, a broadcast of the cases to do).
#include "mpi_transport.hpp"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "wavebuoy/errors.hpp"

#ifdef WAVEBUOY_WITH_MPI
#include <mpi.h>
#endif

namespace wavebuoy::cli {

namespace {

// Started by mpirun / mpiexec / srun with more than one rank?
int launcher_size() {
  for (const char* var : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE", "MPI_LOCALNRANKS"}) {
    if (const char* v = std::getenv(var)) return std::atoi(v);
  }
  return 0;
}

#ifdef WAVEBUOY_WITH_MPI

enum Tag : int { tag_row = 1, tag_failure = 2, tag_done = 3 };

class MpiTransport final : public SweepTransport {
 public:
  MpiTransport() {
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
    MPI_Comm node;
    MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, rank_, MPI_INFO_NULL, &node);
    MPI_Comm_size(node, &local_);
    MPI_Comm_free(&node);
  }
  [[nodiscard]] int rank() const override { return rank_; }
  [[nodiscard]] int size() const override { return size_; }
  [[nodiscard]] int local_size() const override { return local_; }

  void broadcast(std::vector<std::size_t>& todo, bool& ok) override {
    unsigned long long n = ok ? todo.size() : ~0ULL;
    MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD);
    if (n == ~0ULL) {
      ok = false;
      return;
    }
    std::vector<unsigned long long> buf(todo.begin(), todo.end());
    buf.resize(n);
    if (n > 0)
      MPI_Bcast(buf.data(), static_cast<int>(n), MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD);
    todo.assign(buf.begin(), buf.end());
  }
  // A row travels as doubles: the case index (exact below 2^53), then the summary columns.
  void send_row(std::size_t index, std::span<const double> values) override {
    std::vector<double> msg;
    msg.reserve(values.size() + 1);
    msg.push_back(static_cast<double>(index));
    msg.insert(msg.end(), values.begin(), values.end());
    MPI_Send(msg.data(), static_cast<int>(msg.size()), MPI_DOUBLE, 0, tag_row, MPI_COMM_WORLD);
  }
  void send_failure(int kind, const std::string& message) override {
    send(std::string(1, static_cast<char>(kind)) + message, tag_failure);
  }
  void send_done() override { send(std::string(), tag_done); }

  Message poll() override {
    Message m;
    int flag = 0;
    MPI_Status st;
    MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
    if (!flag) return m;
    int count = 0;
    if (st.MPI_TAG == tag_row) {
      MPI_Get_count(&st, MPI_DOUBLE, &count);
      std::vector<double> buf(static_cast<std::size_t>(std::max(count, 1)));
      MPI_Recv(buf.data(), count, MPI_DOUBLE, st.MPI_SOURCE, tag_row, MPI_COMM_WORLD,
               MPI_STATUS_IGNORE);
      m.type = Message::Type::row;
      m.index = static_cast<std::size_t>(buf[0]);
      m.values.assign(buf.begin() + 1, buf.begin() + std::max(count, 1));
      return m;
    }
    MPI_Get_count(&st, MPI_CHAR, &count);
    std::string buf(static_cast<std::size_t>(count), '\0');
    MPI_Recv(buf.data(), count, MPI_CHAR, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD,
             MPI_STATUS_IGNORE);
    if (st.MPI_TAG == tag_failure) {
      m.type = Message::Type::failure;
      m.kind = buf.empty() ? 4 : buf[0];
      m.text = buf.substr(1);
    } else {
      m.type = Message::Type::done;
    }
    return m;
  }

 private:
  void send(const std::string& msg, int tag) {
    MPI_Send(msg.data(), static_cast<int>(msg.size()), MPI_CHAR, 0, tag, MPI_COMM_WORLD);
  }
  int rank_ = 0, size_ = 1, local_ = 1;
};

std::unique_ptr<MpiTransport>& instance() {
  static std::unique_ptr<MpiTransport> t;
  return t;
}

#endif

}  // namespace

SweepTransport* mpi_transport() {
  const int n = launcher_size();
  if (n <= 1) return nullptr;
#ifdef WAVEBUOY_WITH_MPI
  auto& t = instance();
  if (!t) t = std::make_unique<MpiTransport>();
  return t.get();
#else
  throw ConfigError(SourceLocation{"mpirun"}, "",
                    "started with " + std::to_string(n) +
                        " MPI ranks, but this wavebuoy was built without MPI: configure with "
                        "-DWAVEBUOY_WITH_MPI=ON (Open MPI), or run it without mpirun");
#endif
}

int mpi_rank() {
#ifdef WAVEBUOY_WITH_MPI
  if (instance()) return instance()->rank();
#endif
  return 0;
}

bool mpi_active() {
#ifdef WAVEBUOY_WITH_MPI
  return instance() != nullptr;
#else
  return false;
#endif
}

void mpi_finalize() {
#ifdef WAVEBUOY_WITH_MPI
  if (instance()) {
    instance().reset();
    MPI_Finalize();
  }
#endif
}

void mpi_abort(int code) {
#ifdef WAVEBUOY_WITH_MPI
  if (instance()) MPI_Abort(MPI_COMM_WORLD, code);
#endif
  std::exit(code);
}

}  // namespace wavebuoy::cli
