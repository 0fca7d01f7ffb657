#include "http/listener.hpp"

#include <fmt/format.h>

#include <boost/asio/post.hpp>
#include <chrono>

#include "http/log.hpp"
#include "http/session.hpp"
#include "http/shared_state.hpp"

namespace fayin::http {
namespace net = boost::asio;
using tcp = net::ip::tcp;

namespace {
// After an accept error other than a close (EMFILE, ENFILE, ENOBUFS) the listener waits this long before
// accepting again, rather than spinning on an error that persists until some connection closes.
constexpr auto kAcceptRetryDelay = std::chrono::milliseconds(50);
}  // namespace

Listener::Listener(net::io_context& ioc, std::vector<net::io_context*> threads, std::shared_ptr<SharedState> state)
    : ioc_(ioc),
      threads_(std::move(threads)),
      state_(std::move(state)),
      strand_(net::make_strand(ioc)),
      acceptor_(strand_),
      retry_(strand_) {}

std::expected<unsigned short, std::string> Listener::open(const std::string& host, unsigned short port) {
  const auto error = [&](const boost::system::error_code& ec) {
    return std::unexpected(fmt::format("--listen {}:{}: {}", host, port, ec.message()));
  };
  boost::system::error_code ec;
  tcp::resolver resolver(ioc_);
  const auto endpoints = resolver.resolve(host, std::to_string(port), tcp::resolver::passive, ec);
  if (ec) return error(ec);
  if (endpoints.empty()) return error(net::error::host_not_found);
  const tcp::endpoint endpoint = endpoints.begin()->endpoint();
  acceptor_.open(endpoint.protocol(), ec);
  if (ec) return error(ec);
  // A restarted server must not wait for the old one's TIME_WAIT connections to expire.
  acceptor_.set_option(net::socket_base::reuse_address(true), ec);
  if (ec) return error(ec);
  acceptor_.bind(endpoint, ec);
  if (ec) return error(ec);
  acceptor_.listen(net::socket_base::max_listen_connections, ec);
  if (ec) return error(ec);
  const auto bound = acceptor_.local_endpoint(ec);
  if (ec) return error(ec);
  return bound.port();
}

void Listener::run() {
  net::post(strand_, [self = shared_from_this()] { self->do_accept(); });
}

void Listener::close() {
  net::post(strand_, [self = shared_from_this()] {
    boost::system::error_code ignored;
    self->acceptor_.close(ignored);
    self->retry_.cancel();
  });
}

void Listener::do_accept() {
  if (!acceptor_.is_open()) return;
  // Each connection goes to the next thread's io_context, which that thread alone runs (server.cpp): its handlers
  // never run concurrently without a strand, and its frames are paced and written on that thread
  // (ws/frame_clock.hpp). A strand per connection cost a lock, a shared_ptr copy and an allocation of its
  // type-erased executor per write (issue 21's profile).
  net::io_context& owner = threads_.empty() ? ioc_ : *threads_[next_thread_++ % threads_.size()];
  acceptor_.async_accept(owner.get_executor(), [self = shared_from_this()](const boost::system::error_code& ec, tcp::socket socket) {
    self->on_accept(ec, std::move(socket));
  });
}

void Listener::on_accept(const boost::system::error_code& ec, tcp::socket socket) {
  if (ec == net::error::operation_aborted || !acceptor_.is_open()) return;
  if (ec) {
    fail(ec, "accept");
    retry_.expires_after(kAcceptRetryDelay);
    retry_.async_wait([self = shared_from_this()](const boost::system::error_code& wait_ec) { self->on_retry(wait_ec); });
    return;
  }
  if (state_->stopping) return;  // the socket closes here
  const auto open = state_->metrics.connections_open.load(std::memory_order_relaxed);
  if (open >= 0 && static_cast<std::size_t>(open) >= state_->options.limits.max_connections)
    refuse_connection(std::move(socket), state_);
  else
    run_session(std::move(socket), state_);
  do_accept();
}

void Listener::on_retry(const boost::system::error_code& ec) {
  if (ec) return fail(ec, "accept retry");
  do_accept();
}

}  // namespace fayin::http
