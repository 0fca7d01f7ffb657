// One WebSocket viewer (Beast's chat-multi websocket_session): a read loop for control messages, a write
// queue of shared frame messages, and a seat on its thread's clock of its rate (ws/frame_clock.hpp), whose ticks
// ask the Playback what is due. Everything runs on the connection's thread (its handlers and the clock's ticks on
// the same single-threaded io_context); the hub only ever calls shut_down() and end_session(), which post onto it.
#include "ws/viewer_session.hpp"

#include <spdlog/spdlog.h>
#include <boost/asio/io_context.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/strand.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/ssl.hpp>
#include <boost/beast/websocket.hpp>
#include <boost/beast/websocket/ssl.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <deque>
#include <string>

#include "http/json_body.hpp"
#include "stream/wire.hpp"
#include "ws/frame_clock.hpp"
#include "ws/messages.hpp"
#include "ws/playback.hpp"

namespace fayin::ws {
namespace beast = boost::beast;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using nlohmann::json;

namespace {

// Control messages nest at most this deep (they are flat objects); deeper text is refused before parsing.
constexpr std::size_t kMaxControlDepth = 4;
// The kernel's send buffer of a viewer's socket. Left to autotuning it grows to megabytes, seconds of frames
// that a stalled viewer would appear to take; bounded, the send queue (and its drop rule) sees the stall.
// Linux doubles the value; 128 KiB is about 25 frames of the default head.
constexpr int kViewerSendBufferBytes = 128 * 1024;

// Replies waiting to be written; a viewer that sends faster than it reads is closed. (Frames are bounded by
// the drop rule, seek bursts by the keyframe interval, keyframes of a stalled viewer by the lag cut-off.)
constexpr std::size_t kMaxQueuedReplies = 64;
// A close that waits this long for a pending write (a viewer that stopped reading) cuts the connection.
constexpr auto kCloseWait = std::chrono::milliseconds(500);
// play's ahead_ms: how early a frame may come, bundled with others (docs/streaming.md, "Frames ahead").
constexpr double kMaxAhead_ms = 100.0;

// A client's number as a frame index, clamped before the cast (a double beyond size_t is undefined).
std::size_t frame_index(double value, std::size_t frame_count) {
  return static_cast<std::size_t>(std::clamp(value, 0.0, static_cast<double>(frame_count - 1)));
}

// The io_context a connection's executor runs on (http::Server gives each connection its thread's io_context's
// executor; a strand of one is taken too).
net::io_context& io_context_of(const net::any_io_executor& executor) {
  if (const auto* strand = executor.target<net::strand<net::io_context::executor_type>>()) return strand->get_inner_executor().context();
  if (const auto* plain = executor.target<net::io_context::executor_type>()) return plain->context();
  throw std::logic_error("viewer: the connection's executor is not an io_context's");
}

// The memory of a viewer's write in flight (Asio's "allocation" example). The operation of one WebSocket write on a
// beast::tcp_stream is bigger than the blocks Asio recycles itself (1,020 bytes), so without this every write cost
// a malloc and a free of it (at 800 viewers, malloc_consolidate under transfer_op took 4.3 % of the server's
// samples; its CPU went 26.2 → 21.5 % of a core with this, docs/server.md). One write is in flight at a time;
// anything else allocated meanwhile goes to operator new.
class WriteMemory {
 public:
  void* allocate(std::size_t size) {
    if (in_use_ || size > sizeof storage_) return ::operator new(size);
    in_use_ = true;
    return storage_;
  }
  void deallocate(void* p) {
    if (p == storage_)
      in_use_ = false;
    else
      ::operator delete(p);
  }

 private:
  alignas(std::max_align_t) unsigned char storage_[2048];
  bool in_use_ = false;
};

template <class T>
class WriteAllocator {
 public:
  using value_type = T;
  explicit WriteAllocator(WriteMemory* memory) noexcept : memory_(memory) {}
  template <class U>
  WriteAllocator(const WriteAllocator<U>& other) noexcept : memory_(other.memory_) {}
  T* allocate(std::size_t n) { return static_cast<T*>(memory_->allocate(sizeof(T) * n)); }
  void deallocate(T* p, std::size_t) { memory_->deallocate(p); }
  template <class U>
  bool operator==(const WriteAllocator<U>& other) const noexcept {
    return memory_ == other.memory_;
  }

 private:
  template <class>
  friend class WriteAllocator;
  WriteMemory* memory_;
};

// A write's completion handler whose operations allocate from the viewer's WriteMemory (Asio's associated
// allocator: allocator_type and get_allocator()).
template <class Handler>
struct WithWriteMemory {
  using allocator_type = WriteAllocator<void>;
  allocator_type get_allocator() const noexcept { return allocator_type(memory); }
  template <class... Args>
  void operator()(Args&&... args) {
    handler(std::forward<Args>(args)...);
  }
  Handler handler;
  WriteMemory* memory;
};

template <class Stream>
class ViewerSession : public Viewer, public FrameTicked, public std::enable_shared_from_this<ViewerSession<Stream>> {
 public:
  ViewerSession(std::shared_ptr<StreamHub> hub, Stream&& stream, AdmittedSession session)
      : hub_(std::move(hub)),
        ws_(std::move(stream)),
        timer_(ws_.get_executor()),
        clocks_(FrameClocks::of(io_context_of(ws_.get_executor()))),
        session_(std::move(session)) {}

  ~ViewerSession() override {
    hub_->leave(this);
    if (!joined_) return;
    hub_->metrics().viewers_open.fetch_sub(1, std::memory_order_relaxed);
    hub_->metrics().connections_open.fetch_sub(1, std::memory_order_relaxed);
  }

  void run(http::HttpRequest request) {
    const ViewerLimits& limits = hub_->limits();
    beast::get_lowest_layer(ws_).expires_never();  // the websocket stream keeps its own timeouts
    websocket::stream_base::timeout timeouts{};
    timeouts.handshake_timeout = limits.handshake_timeout;
    timeouts.idle_timeout = limits.idle_timeout;
    timeouts.keep_alive_pings = true;
    ws_.set_option(timeouts);
    ws_.read_message_max(limits.message_bytes);
    // One frame, one WebSocket frame, one write: no fragmenting into 4 KiB pieces.
    ws_.auto_fragment(false);
    auto& socket = beast::get_lowest_layer(ws_).socket();
    beast::error_code ec;
    socket.set_option(net::ip::tcp::no_delay(true), ec);  // a frame waits for no ACK (Nagle) before it leaves
    socket.set_option(net::socket_base::send_buffer_size(kViewerSendBufferBytes), ec);
    ws_.set_option(websocket::stream_base::decorator([](websocket::response_type& res) { res.set(beast::http::field::server, "fayin"); }));
    ws_.async_accept(request, beast::bind_front_handler(&ViewerSession::on_accept, this->shared_from_this()));
  }

  void shut_down() override {
    net::post(ws_.get_executor(),
              [self = this->shared_from_this()] { self->close(websocket::close_code::going_away, "server shutting down"); });
  }

  void end_session() override {
    net::post(ws_.get_executor(), [self = this->shared_from_this()] {
      self->close(static_cast<websocket::close_code>(kCloseSessionEnded), "the session has ended; sign in again");
    });
  }

 private:
  void fail(beast::error_code ec, const char* what) {
    if (ec == net::error::operation_aborted || ec == websocket::error::closed) return;
    spdlog::debug("viewer: {}: {}", what, ec.message());
  }

  void on_accept(beast::error_code ec) {
    if (ec) return fail(ec, "accept");
    if (!hub_->join(this, this->weak_from_this(), session_)) return close(websocket::close_code::going_away, "server shutting down");
    hub_->metrics().viewers_open.fetch_add(1, std::memory_order_relaxed);
    hub_->metrics().connections_open.fetch_add(1, std::memory_order_relaxed);
    joined_ = true;
    do_read();
  }

  void do_read() { ws_.async_read(buffer_, beast::bind_front_handler(&ViewerSession::on_read, this->shared_from_this())); }

  void on_read(beast::error_code ec, std::size_t) {
    if (ec) {
      FrameClocks::leave(*this);
      timer_.cancel();
      return fail(ec, "read");
    }
    const std::string text = beast::buffers_to_string(buffer_.data());
    buffer_.consume(buffer_.size());
    // Nothing escapes an Asio handler: a control message that throws is answered, not fatal.
    try {
      if (!ws_.got_text())
        enqueue_text(error_message("bad_message", "control messages are JSON text; binary messages are not accepted"));
      else
        handle(text);
    } catch (const std::exception& e) {
      spdlog::error("event=viewer_message_failed error=\"{}\"", e.what());
      enqueue_text(error_message("internal_error", "the server failed on this control message"));
    }
    if (!closing_) do_read();
  }

  void handle(const std::string& text) {
    if (http::find_nesting_over(text, kMaxControlDepth))
      return enqueue_text(error_message("bad_message", "control message nested deeper than " + std::to_string(kMaxControlDepth)));
    json m = json::parse(text, nullptr, false);
    if (m.is_discarded() || !m.is_object() || !m.contains("type") || !m["type"].is_string())
      return enqueue_text(error_message("bad_message", "a control message is a JSON object with a string 'type'"));
    const std::string type = m["type"];
    const auto now = Playback::Clock::now();
    auto number = [&m](const char* key, double fallback) -> std::optional<double> {
      if (!m.contains(key)) return fallback;
      if (!m[key].is_number()) return std::nullopt;
      return m[key].get<double>();
    };
    if (type == "play") {
      if (!m.contains("clip") || !m["clip"].is_string())
        return enqueue_text(error_message("bad_message", "play: 'clip' (a clip id) is required"));
      const std::string id = m["clip"];
      auto clip = hub_->cache().find(id);
      if (clip && clip->frame_count == 0) return enqueue_text(error_message("empty_clip", "play: clip '" + id + "' has no frames"));
      if (!clip)
        return enqueue_text(
            error_message("clip_not_found", "play: clip '" + id.substr(0, 64) + "' is not in the cache; POST /api/v1/clips first"));
      const auto speed = number("speed", 1.0);
      const auto from = number("frame", 0.0);
      if (!speed || !(*speed >= kMinSpeed && *speed <= kMaxSpeed))
        return enqueue_text(error_message("bad_message", "play: 'speed' must be a number in [0.05, 4]"));
      if (!from || !(*from >= 0)) return enqueue_text(error_message("bad_message", "play: 'frame' must be a number >= 0"));
      if (m.contains("loop") && !m["loop"].is_boolean())
        return enqueue_text(error_message("bad_message", "play: 'loop' must be true or false"));
      const auto ahead_ms = number("ahead_ms", 0.0);
      if (!ahead_ms || !(*ahead_ms >= 0 && *ahead_ms <= kMaxAhead_ms))
        return enqueue_text(error_message("bad_message", "play: 'ahead_ms' must be a number in [0, 100]"));
      ahead_s_ = *ahead_ms / 1000.0;
      drop_queued_frames();
      last_on_time_ = now;
      const std::size_t frame = frame_index(*from, clip->frame_count);
      playback_.play(clip, *speed, m.value("loop", false), frame, on_clock(clip->request.fps * *speed, now));
      enqueue_text({{"type", "playing"},
                    {"clip", clip->id},
                    {"frames", clip->frame_count},
                    {"fps", clip->request.fps},
                    {"speed", playback_.speed()},
                    {"loop", playback_.loop()},
                    {"ahead_ms", ahead_s_ * 1000.0},
                    {"frame", frame},
                    {"keyframe_interval", clip->keyframe_interval},
                    {"vertex_count", clip->head->layout.vertex_count},
                    {"duration_ms", clip->timeline.duration_s * 1000.0}});
    } else if (type == "pause") {
      playback_.pause(now);
      enqueue_text({{"type", "paused"}, {"frame", playback_.next_frame()}});
    } else if (type == "resume") {
      last_on_time_ = now;
      playback_.resume(playback_.paused() ? on_clock(rate(), now) : now);
      enqueue_text({{"type", "resumed"}, {"frame", playback_.next_frame()}});
    } else if (type == "seek") {
      const auto frame = number("frame", -1.0);
      if (!playback_.clip()) return enqueue_text(error_message("not_playing", "seek: no clip is playing"));
      if (!frame || !(*frame >= 0)) return enqueue_text(error_message("bad_message", "seek: 'frame' must be a number >= 0"));
      drop_queued_frames();
      last_on_time_ = now;
      const std::size_t target = frame_index(*frame, playback_.clip()->frame_count);
      playback_.seek(target, on_clock(rate(), now));
      enqueue_text({{"type", "seeked"}, {"frame", target}});
    } else if (type == "speed") {
      const auto speed = number("speed", -1.0);
      if (!speed || !(*speed >= kMinSpeed && *speed <= kMaxSpeed))
        return enqueue_text(error_message("bad_message", "speed: 'speed' must be a number in [0.05, 4]"));
      playback_.set_speed(*speed, playback_.clip() ? on_clock(playback_.clip()->request.fps * *speed, now) : now);
      enqueue_text({{"type", "speed"}, {"speed", playback_.speed()}});
    } else if (type == "loop") {
      if (!m.contains("on") || !m["on"].is_boolean()) return enqueue_text(error_message("bad_message", "loop: 'on' must be true or false"));
      playback_.set_loop(m["on"].get<bool>());
      enqueue_text({{"type", "loop"}, {"on", playback_.loop()}});
    } else if (type == "stop") {
      drop_queued_frames();
      playback_.stop();
      enqueue_text({{"type", "stopped"}});
    } else {
      return enqueue_text(error_message("bad_message", "unknown control message type '" + type.substr(0, 32) + "'"));
    }
    schedule(now);
  }

  // The frames per second the playing clip's frames are due at.
  double rate() const { return playback_.clip()->request.fps * playback_.speed(); }

  // Seats the viewer on its thread's clock (a seated viewer keeps its seat) and gives the time to anchor its frames
  // at: the last frame slot (1 / rate_hz apart from the clock's ticks) at or before now, so that every frame falls
  // on a slot and the first is due at most one frame interval before now. Without frames ahead the clock ticks at
  // rate_hz and each tick writes the frame of its slot. With them (ahead(): ahead_ms holds two frame intervals or
  // more) it ticks at rate_hz / bundle_ and each tick T writes the frames of the bundle_ slots after it,
  // (T, T + bundle_ / rate_hz], in one message: every frame comes at least one interval and at most ahead_ms early
  // (docs/streaming.md, "Frames ahead").
  Playback::Clock::time_point on_clock(double rate_hz, Playback::Clock::time_point now) {
    bundle_ = frames_per_write(rate_hz);
    const auto tick = clocks_.join(this->shared_from_this(), rate_hz / static_cast<double>(bundle_), now);
    next_tick_ = tick + duration_of(static_cast<double>(bundle_) / rate_hz);
    const double slot = std::min(std::floor(std::chrono::duration<double>(now - tick).count() * rate_hz), static_cast<double>(bundle_ - 1));
    return tick + duration_of(slot / rate_hz);
  }

  static Playback::Clock::duration duration_of(double seconds) {
    return std::chrono::duration_cast<Playback::Clock::duration>(std::chrono::duration<double>(seconds));
  }

  // Frames ahead: its ticks write the bundle_ slots after them (frames_per_write gives 1 without).
  bool ahead() const { return bundle_ >= 2; }

  // The frames a write carries at rate_hz: as many frame intervals as ahead_ms holds (the last comes at most
  // ahead_ms early), 1 below two, and at most half the queue's room, so that a bundle being written and the next
  // queued do not drop deltas.
  std::size_t frames_per_write(double rate_hz) const {
    const auto fit = static_cast<std::size_t>(std::floor(ahead_s_ * rate_hz + 1e-9));
    if (fit < 2) return 1;
    return std::min<std::size_t>(fit, std::max<std::size_t>(1, hub_->limits().max_queued_frames / 2));
  }

  // Half the interval of the clock the viewer sits on (bundle_ frame intervals): a tick's due time less this is the
  // tick.
  Playback::Clock::duration tick_half() const {
    return playback_.clip() ? duration_of(0.5 * static_cast<double>(bundle_) / rate()) : Playback::Clock::duration{};
  }

  // How far past its tick a write reaches in due time: its own slot, or with frames ahead the bundle_ slots after it;
  // half a slot more, so that rounding never misses one.
  Playback::Clock::duration write_reach() const {
    if (!playback_.clip()) return {};
    return duration_of((ahead() ? static_cast<double>(bundle_) + 0.5 : 0.5) / rate());
  }

  // Frames not yet written belong to what played before this command; the viewer no longer wants them.
  void drop_queued_frames() {
    // The front message is being written when writing_: it stays.
    const auto first = queue_.begin() + (writing_ && !queue_.empty() ? 1 : 0);
    queue_.erase(std::remove_if(first, queue_.end(), [](const Outgoing& o) { return o.binary; }), queue_.end());
    queued_frames_ = 0;
    for (const Outgoing& o : queue_) queued_frames_ += o.frame_count();
  }

  // After a command: what is due now (a play's or seek's frames up to its target) goes at once; a playing
  // viewer keeps its seat on its rate's clock for the rest, and so does a paused one whose seek's frames are not
  // all made yet (a clip still being made); any other leaves it.
  void schedule(Playback::Clock::time_point now) {
    const auto next = playback_.next_time();
    // With frames ahead, what is due up to the clock's next tick goes now: that tick's write starts after it.
    const auto reach = ahead() && playback_.clip() && next_tick_ > now ? next_tick_ + duration_of(0.5 / rate()) : now;
    if (next && *next <= reach) send_due(reach, now);
    if (!on_the_clock()) return FrameClocks::leave(*this);
    on_clock(rate(), now);
  }

  bool on_the_clock() const { return !closing_ && (playback_.playing() || playback_.flushing()); }

  // A tick of the clock the viewer sits on (on this connection's thread); due is the tick plus half the clock's
  // interval (FrameClocks).
  void on_tick(Playback::Clock::time_point due, Playback::Clock::time_point now) override {
    const auto tick = due - tick_half();
    if (!closing_) send_due(tick + write_reach(), now, tick);
    if (!on_the_clock()) FrameClocks::leave(*this);
  }

  // Queues the frames due by `due_by`; now: the time, for the lag rules; tick: the tick the write belongs to, where
  // a playback that waited for a frame being made goes on from (Playback::advance).
  void send_due(Playback::Clock::time_point due_by, Playback::Clock::time_point now, std::optional<Playback::Clock::time_point> tick = {}) {
    if (writing_ && now - write_started_ > hub_->limits().max_lag) return drop_lagging();
    const std::size_t limit = hub_->limits().max_queued_frames;
    Playback::Due due = playback_.advance(due_by, queued_frames_ < limit ? limit - queued_frames_ : 0, tick);
    // Counted only when there is something to count: both network threads share the counter's cache line.
    if (due.dropped > 0) hub_->metrics().frames_dropped.fetch_add(due.dropped, std::memory_order_relaxed);
    // A viewer that has lost every delta for max_lag cannot keep up: close it rather than feed it keyframes.
    if (due.dropped == 0)
      last_on_time_ = now;
    else if (now - last_on_time_ > hub_->limits().max_lag)
      return drop_lagging();
    if (ahead() && due.frames.size() >= 2)
      enqueue_bundle(due, now);
    else
      for (auto& f : due.frames) enqueue({std::move(f), true, {}});
    if (due.ended) enqueue_text({{"type", "ended"}, {"clip", playback_.clip()->id}});
  }

  // A viewer whose write has been pending for max_lag cannot take even a close frame: cut the connection.
  void drop_lagging() {
    hub_->metrics().viewers_closed_lagging.fetch_add(1, std::memory_order_relaxed);
    spdlog::info("event=viewer_closed reason=lagging max_lag_ms={}", hub_->limits().max_lag.count());
    closing_ = true;
    FrameClocks::leave(*this);
    timer_.cancel();
    beast::get_lowest_layer(ws_).socket().close();
  }

  // A message to write: a text reply, a frame, or a bundle (its header in message, its frames after it).
  struct Outgoing {
    std::shared_ptr<const std::string> message;
    bool binary = false;
    std::vector<std::shared_ptr<const std::string>> bundled;  // a bundle's frames

    std::size_t frame_count() const { return !binary ? 0 : bundled.empty() ? 1 : bundled.size(); }
  };

  void enqueue_text(const json& j) { enqueue({ws::text_of(j), false, {}}); }

  // The due frames as one message (stream/wire.hpp's bundle), each with how long after it leaves it is due.
  void enqueue_bundle(Playback::Due& due, Playback::Clock::time_point now) {
    std::vector<stream::BundleEntry> entries(due.frames.size());
    for (std::size_t i = 0; i < entries.size(); ++i) {
      const auto wait = std::chrono::duration_cast<std::chrono::microseconds>(due.times[i] - now).count();
      entries[i] = {static_cast<std::uint32_t>(due.frames[i]->size()), static_cast<std::uint32_t>(std::max<std::int64_t>(wait, 0))};
    }
    enqueue({std::make_shared<const std::string>(stream::bundle_header(entries)), true, std::move(due.frames)});
  }

  void enqueue(Outgoing o) {
    if (closing_) return;
    if (!o.binary && std::count_if(queue_.begin(), queue_.end(), [](const Outgoing& q) { return !q.binary; }) >=
                         static_cast<std::ptrdiff_t>(kMaxQueuedReplies)) {
      hub_->metrics().viewers_closed_lagging.fetch_add(1, std::memory_order_relaxed);
      return close(websocket::close_code::policy_error, "too many unread messages");
    }
    queued_frames_ += o.frame_count();
    queue_.push_back(std::move(o));
    if (!writing_) do_write();
  }

  // One WebSocket message, one write: a bundle's header and frames go as one buffer sequence, never copied.
  void do_write() {
    writing_ = true;
    write_started_ = Playback::Clock::now();
    const Outgoing& o = queue_.front();
    ws_.binary(o.binary);
    buffers_.clear();
    buffers_.push_back(net::buffer(*o.message));
    for (const auto& f : o.bundled) buffers_.push_back(net::buffer(*f));
    ws_.async_write(buffers_,
                    WithWriteMemory{beast::bind_front_handler(&ViewerSession::on_write, this->shared_from_this()), &write_memory_});
  }

  void on_write(beast::error_code ec, std::size_t bytes) {
    writing_ = false;
    if (ec) {
      FrameClocks::leave(*this);
      timer_.cancel();
      return fail(ec, "write");
    }
    if (const std::size_t frames = queue_.front().frame_count(); frames > 0) {
      queued_frames_ -= frames;
      hub_->metrics().frames_sent.fetch_add(frames, std::memory_order_relaxed);
      hub_->metrics().bytes_sent.fetch_add(bytes, std::memory_order_relaxed);
    }
    queue_.pop_front();
    if (closing_) return do_close();
    if (!queue_.empty()) do_write();
  }

  void close(websocket::close_code code, const char* reason) {
    if (closing_) return;
    closing_ = true;
    close_reason_ = websocket::close_reason(code, reason);
    FrameClocks::leave(*this);
    timer_.cancel();
    if (!writing_) return do_close();
    // The pending write may never finish (a viewer that stopped reading): give it a moment, then cut.
    timer_.expires_after(kCloseWait);
    timer_.async_wait([self = this->shared_from_this()](beast::error_code ec) {
      if (!ec && self->writing_) beast::get_lowest_layer(self->ws_).socket().close();
    });
  }

  void do_close() {
    if (close_sent_ || !ws_.is_open()) return;
    close_sent_ = true;
    ws_.async_close(close_reason_, [self = this->shared_from_this()](beast::error_code ec) {
      if (ec) self->fail(ec, "close");
    });
  }

  std::shared_ptr<StreamHub> hub_;
  websocket::stream<Stream> ws_;
  net::steady_timer timer_;  // the close wait only: frames are paced by clocks_
  FrameClocks& clocks_;      // this thread's clocks
  beast::flat_buffer buffer_;
  Playback playback_;
  std::deque<Outgoing> queue_;
  std::vector<net::const_buffer> buffers_;  // the front message's, while it is written
  WriteMemory write_memory_;                // the write's operations
  std::size_t queued_frames_ = 0;
  double ahead_s_ = 0.0;                   // the last play's ahead_ms
  std::size_t bundle_ = 1;                 // frames per write at the rate of the clock it sits on
  Playback::Clock::time_point next_tick_;  // the clock's next tick after the last on_clock
  bool writing_ = false;
  Playback::Clock::time_point write_started_;
  Playback::Clock::time_point last_on_time_;  // the last tick at which nothing was dropped
  bool closing_ = false;
  bool close_sent_ = false;
  bool joined_ = false;
  websocket::close_reason close_reason_;
  const AdmittedSession session_;  // the sign-in session it was admitted with
};

}  // namespace

void start_viewer(std::shared_ptr<StreamHub> hub, beast::tcp_stream&& stream, http::HttpRequest&& request, AdmittedSession session) {
  std::make_shared<ViewerSession<beast::tcp_stream>>(std::move(hub), std::move(stream), std::move(session))->run(std::move(request));
}

void start_viewer(std::shared_ptr<StreamHub> hub, beast::ssl_stream<beast::tcp_stream>&& stream, http::HttpRequest&& request,
                  AdmittedSession session) {
  std::make_shared<ViewerSession<beast::ssl_stream<beast::tcp_stream>>>(std::move(hub), std::move(stream), std::move(session))
      ->run(std::move(request));
}

namespace {

// What admit_with found, when it found a session (a std::any of another type, or none: no session to check).
AdmittedSession admitted_session(const std::any& admitted) {
  if (const auto* session = std::any_cast<AdmittedSession>(&admitted)) return *session;
  return {};
}

}  // namespace

http::WebSocketHandlers websocket_handlers(std::shared_ptr<StreamHub> hub) {
  http::WebSocketHandlers h;
  h.plain = [hub](beast::tcp_stream&& s, http::HttpRequest&& r) { start_viewer(hub, std::move(s), std::move(r)); };
  h.tls = [hub](beast::ssl_stream<beast::tcp_stream>&& s, http::HttpRequest&& r) { start_viewer(hub, std::move(s), std::move(r)); };
  h.plain_admitted = [hub](beast::tcp_stream&& s, http::HttpRequest&& r, std::any admitted) {
    start_viewer(hub, std::move(s), std::move(r), admitted_session(admitted));
  };
  h.tls_admitted = [hub](beast::ssl_stream<beast::tcp_stream>&& s, http::HttpRequest&& r, std::any admitted) {
    start_viewer(hub, std::move(s), std::move(r), admitted_session(admitted));
  };
  return h;
}

}  // namespace fayin::ws
