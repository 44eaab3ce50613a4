#include "game/redis_connection.h"

#include <hiredis/hiredis.h>
#include <sys/socket.h>

namespace kumite {
namespace {

timeval toTimeval(std::chrono::milliseconds ms) {
  timeval tv{};
  tv.tv_sec = static_cast<decltype(tv.tv_sec)>(ms.count() / 1000);
  tv.tv_usec = static_cast<decltype(tv.tv_usec)>((ms.count() % 1000) * 1000);
  return tv;
}

}  // namespace

void RedisReplyFree::operator()(redisReply* r) const { freeReplyObject(r); }

std::unique_ptr<RedisConnection> RedisConnection::open(const RedisTarget& target, std::chrono::milliseconds timeout,
                                                       std::chrono::milliseconds command_timeout, std::string& error) {
  const std::string server = target.host + ":" + std::to_string(target.port);
  redisContext* ctx = redisConnectWithTimeout(target.host.c_str(), target.port, toTimeval(timeout));
  if (!ctx) {
    error = "cannot connect to Redis at " + server + ": out of memory";
    return nullptr;
  }
  if (ctx->err) {
    error = "cannot connect to Redis at " + server + ": " + ctx->errstr;
    redisFree(ctx);
    return nullptr;
  }
  if (redisSetTimeout(ctx, toTimeval(command_timeout)) != REDIS_OK) {
    error = "cannot set a timeout on the connection to Redis at " + server;
    redisFree(ctx);
    return nullptr;
  }
  return std::unique_ptr<RedisConnection>(new RedisConnection(ctx, server));
}

RedisConnection::RedisConnection(redisContext* ctx, std::string server) : ctx_(ctx), server_(std::move(server)) {}

RedisConnection::~RedisConnection() {
  const std::lock_guard lock(fd_mutex_);
  redisFree(ctx_);
  ctx_ = nullptr;
}

void RedisConnection::broke(const std::string& during) {
  usable_ = false;
  error_ = "Redis at " + server_ + ": " + during + ": " + (ctx_->err ? std::string(ctx_->errstr) : std::string("no reply"));
}

RedisReply RedisConnection::command(const std::vector<std::string_view>& args) {
  std::vector<RedisReply> replies;
  if (!pipeline({args}, replies) || replies.empty()) return nullptr;
  return std::move(replies.front());
}

bool RedisConnection::pipeline(const std::vector<std::vector<std::string_view>>& commands, std::vector<RedisReply>& replies) {
  replies.clear();
  if (!usable_) return false;
  for (const auto& args : commands) {
    std::vector<const char*> argv;
    std::vector<std::size_t> lens;
    for (const auto& a : args) {
      argv.push_back(a.data());
      lens.push_back(a.size());
    }
    if (redisAppendCommandArgv(ctx_, static_cast<int>(argv.size()), argv.data(), lens.data()) != REDIS_OK) {
      broke("sending a command");
      return false;
    }
  }
  for (std::size_t i = 0; i < commands.size(); ++i) {
    void* reply = nullptr;
    if (redisGetReply(ctx_, &reply) != REDIS_OK || !reply) {
      broke("waiting for a reply");
      return false;
    }
    replies.emplace_back(static_cast<redisReply*>(reply));
  }
  return true;
}

void RedisConnection::setCommandTimeout(std::chrono::milliseconds timeout) { redisSetTimeout(ctx_, toTimeval(timeout)); }

void RedisConnection::interrupt() {
  const std::lock_guard lock(fd_mutex_);
  if (ctx_ && ctx_->fd >= 0) ::shutdown(ctx_->fd, SHUT_RDWR);
}

std::string describeReply(const redisReply* r) {
  if (!r) return "no reply";
  switch (r->type) {
    case REDIS_REPLY_ERROR:
    case REDIS_REPLY_STATUS: return std::string(r->str, r->len);
    case REDIS_REPLY_STRING: return "a string";
    case REDIS_REPLY_ARRAY: return "an array of " + std::to_string(r->elements);
    case REDIS_REPLY_INTEGER: return "the integer " + std::to_string(r->integer);
    case REDIS_REPLY_NIL: return "nil";
  }
  return "a reply of type " + std::to_string(r->type);
}

}  // namespace kumite
