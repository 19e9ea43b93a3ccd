// A TCP stream whose writes are gathered and sent together: the layer under each WebSocket
// connection. While its owner holds it, every write (the frames a handler queued, and any pong
// Beast answers meanwhile) is copied into one buffer that goes out in a single send when the
// owner releases it; unheld, a write goes out at once, or with the next send if one is on its
// way. A score's reply and its event so cost one system call and one TCP segment, not four
// calls (cork, two sends, uncork), which on loopback made up a fifth of the server's time.
//
// Backpressure is kept: a write is reported done at once only while a bounded number of bytes
// waits; beyond that it is reported done when the send in flight completes, as a socket would.
// Included by web_server.cc only (Beast is slow to compile).
#pragma once

#include <boost/asio/any_completion_handler.hpp>
#include <boost/asio/async_result.hpp>
#include <boost/asio/buffer.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/write.hpp>
#include <boost/beast/core/basic_stream.hpp>
#include <boost/beast/core/bind_handler.hpp>
#include <boost/beast/core/error.hpp>
#include <boost/beast/core/role.hpp>
#include <boost/beast/core/tcp_stream.hpp>
#include <boost/beast/websocket/teardown.hpp>
#include <cstddef>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace odori::net {

class CoalescingStream {
 public:
  using next_layer_type = boost::beast::tcp_stream;
  using executor_type = next_layer_type::executor_type;
  /// Bytes that may wait behind a send in flight before writes are held back.
  static constexpr std::size_t kMaxWaiting = 256 * 1024;
  /// A buffer grown larger than this by one big message is given back once it is sent.
  static constexpr std::size_t kKeptCapacity = 16 * 1024;

  explicit CoalescingStream(boost::asio::ip::tcp::socket socket)
      : core_(std::make_shared<Core>(std::move(socket))) {}

  executor_type get_executor() noexcept { return core_->stream.get_executor(); }
  next_layer_type& next_layer() noexcept { return core_->stream; }
  const next_layer_type& next_layer() const noexcept { return core_->stream; }

  /// Gathers writes until `Release`.
  void Hold() { core_->held = true; }
  /// Sends what was gathered.
  void Release() {
    core_->held = false;
    Core::Send(core_);
  }

  template <class MutableBuffers, class Token>
  auto async_read_some(const MutableBuffers& buffers, Token&& token) {
    return core_->stream.async_read_some(buffers, std::forward<Token>(token));
  }

  template <class ConstBuffers, class Token>
  auto async_write_some(const ConstBuffers& buffers, Token&& token) {
    return boost::asio::async_initiate<Token, void(boost::beast::error_code, std::size_t)>(
        [core = core_](auto handler, const ConstBuffers& b) {
          Core::Gather(core, b, std::move(handler));
        },
        token, buffers);
  }

  /// The WebSocket closing handshake ends here: once everything gathered has been sent.
  template <class Handler>
  friend void async_teardown(boost::beast::role_type role, CoalescingStream& s,
                             Handler&& handler) {
    auto teardown = [role, core = s.core_, h = std::forward<Handler>(handler)]() mutable {
      using boost::beast::websocket::async_teardown;
      async_teardown(role, core->stream, std::move(h));
    };
    Core::Send(s.core_);  // a close is no time to hold anything back
    if (auto waiters = s.core_->in_flight_waiters.lock(); waiters && s.core_->sending)
      waiters->after_sent.emplace_back(std::move(teardown));
    else
      teardown();
  }
  friend void teardown(boost::beast::role_type role, CoalescingStream& s,
                       boost::beast::error_code& ec) {
    using boost::beast::websocket::teardown;
    teardown(role, s.core_->stream, ec);
  }

 private:
  using WriteHandler =
      boost::asio::any_completion_handler<void(boost::beast::error_code, std::size_t)>;

  struct Blocked {
    WriteHandler handler;
    std::size_t bytes;
  };
  // What waits for the send in flight. The send owns it, not the Core: a waiting handler holds
  // Beast's stream, which holds the Core, and a send dropped unfinished (the I/O context shut
  // down) must take them with it.
  struct Waiters {
    std::vector<Blocked> blocked;
    std::vector<boost::asio::any_completion_handler<void()>> after_sent;
  };

  // Shared with the send in flight, so that it outlives a connection dropped meanwhile.
  struct Core {
    explicit Core(boost::asio::ip::tcp::socket socket) : stream(std::move(socket)) {}

    template <class ConstBuffers, class Handler>
    static void Gather(const std::shared_ptr<Core>& core, const ConstBuffers& buffers,
                       Handler handler) {
      const std::size_t n = boost::asio::buffer_size(buffers);
      if (core->failed) {
        return boost::asio::post(core->stream.get_executor(),
                                 boost::beast::bind_front_handler(std::move(handler),
                                                                  core->failed, 0));
      }
      const std::size_t at = core->waiting.size();
      core->waiting.resize(at + n);
      boost::asio::buffer_copy(boost::asio::buffer(core->waiting.data() + at, n), buffers);
      if (core->sending && core->waiting.size() > kMaxWaiting) {
        if (auto waiters = core->in_flight_waiters.lock())
          return waiters->blocked.push_back({WriteHandler(std::move(handler)), n});
      }
      boost::asio::post(core->stream.get_executor(),
                        boost::beast::bind_front_handler(std::move(handler),
                                                         boost::beast::error_code{}, n));
      if (!core->held) Send(core);
    }

    static void Send(const std::shared_ptr<Core>& core) {
      if (core->sending || core->waiting.empty()) return;
      core->sending = true;
      core->in_flight.swap(core->waiting);
      core->waiting.clear();
      auto waiters = std::make_shared<Waiters>();
      core->in_flight_waiters = waiters;
      boost::asio::async_write(core->stream, boost::asio::buffer(core->in_flight),
                               [core, waiters](boost::beast::error_code ec, std::size_t) {
                                 Sent(core, std::move(*waiters), ec);
                               });
    }

    static void Sent(const std::shared_ptr<Core>& core, Waiters done, boost::beast::error_code ec) {
      core->sending = false;
      core->in_flight.clear();
      if (core->in_flight.capacity() > kKeptCapacity) core->in_flight.shrink_to_fit();
      if (ec && !core->failed) {
        core->failed = ec;
        core->waiting.clear();
        boost::beast::error_code ignored;
        core->stream.socket().close(ignored);  // the read loop ends and the owner finishes
      }
      for (Blocked& b : done.blocked)
        std::move(b.handler)(core->failed, core->failed ? 0 : b.bytes);
      if (!core->held) Send(core);
      auto next = core->in_flight_waiters.lock();
      for (auto& f : done.after_sent) {
        if (core->sending && next)
          next->after_sent.push_back(std::move(f));  // not all sent yet: after the next send
        else
          std::move(f)();
      }
    }

    next_layer_type stream;
    std::string waiting, in_flight;
    std::weak_ptr<Waiters> in_flight_waiters;
    boost::beast::error_code failed;
    bool held = false, sending = false;
  };

  std::shared_ptr<Core> core_;
};

}  // namespace odori::net
