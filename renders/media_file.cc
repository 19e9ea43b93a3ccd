// The only file that sees FFmpeg's libraries (libavformat, libavcodec, libswscale, libswresample).
#include "renders/media_file.h"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/channel_layout.h>
#include <libavutil/opt.h>
#include <libswresample/swresample.h>
#include <libswscale/swscale.h>
}

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>

#include "common/check.h"

namespace odori::renders {
namespace {

std::string AvError(int code) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(code, text, sizeof text);
  return text;
}

// One stream being encoded.
struct StreamEncoder {
  AVCodecContext* codec = nullptr;
  AVStream* stream = nullptr;
  ~StreamEncoder() { avcodec_free_context(&codec); }
};

// FFmpeg's own notes (x264's settings, the MP4 index moving) would land on a user's terminal;
// errors still reach it, and every failure comes back as an Error as well.
void QuietLibraries() {
  static std::once_flag once;
  std::call_once(once, [] { av_log_set_level(AV_LOG_ERROR); });
}

// Input samples are fed to the resampler in chunks of this many.
constexpr int kResampleChunk = 4096;

}  // namespace

struct MediaFileWriter::Impl {
  std::string path;
  AVFormatContext* out = nullptr;
  bool finished = false;
  StreamEncoder video, audio;
  SwsContext* to_yuv = nullptr;
  AVFrame* picture = nullptr;
  AVPacket* packet = nullptr;
  int width = 0, height = 0;
  double fps = 25;
  std::int64_t frames = 0;

  // Sound: the music resampled to the encoder's rate as frames need it.
  bool has_sound = false;
  Soundtrack sound;
  SwrContext* resampler = nullptr;
  AVFrame* sound_frame = nullptr;
  std::int64_t next_source_sample = 0;  // may be negative: silence before the music
  std::vector<float> resampled;         // at the encoder's rate, not yet encoded
  std::int64_t sound_samples_sent = 0;  // at the encoder's rate

  ~Impl() {
    if (out) {
      if (out->pb) avio_closep(&out->pb);
      avformat_free_context(out);
    }
    sws_freeContext(to_yuv);
    av_frame_free(&picture);
    av_frame_free(&sound_frame);
    av_packet_free(&packet);
    swr_free(&resampler);
  }

  Error Failure(const std::string& what, int code) const {
    return Error{path, what + ": " + AvError(code)};
  }

  // Sends a frame (nullptr: end of stream) and writes every packet the encoder has ready.
  Result<void> Encode(StreamEncoder& e, const AVFrame* frame) {
    int rc = avcodec_send_frame(e.codec, frame);
    if (rc < 0) return Failure("cannot encode", rc);
    for (;;) {
      rc = avcodec_receive_packet(e.codec, packet);
      if (rc == AVERROR(EAGAIN) || rc == AVERROR_EOF) return {};
      if (rc < 0) return Failure("cannot encode", rc);
      av_packet_rescale_ts(packet, e.codec->time_base, e.stream->time_base);
      packet->stream_index = e.stream->index;
      rc = av_interleaved_write_frame(out, packet);
      if (rc < 0) return Failure("write failed (disk full?)", rc);
    }
  }

  // One more chunk of the music (or silence around it) through the resampler.
  Result<void> Resample() {
    std::vector<float> chunk(kResampleChunk, 0.0f);
    for (int i = 0; i < kResampleChunk; ++i) {
      const std::int64_t s = next_source_sample + i;
      if (s >= 0 && s < static_cast<std::int64_t>(sound.samples.size()))
        chunk[i] = sound.samples[static_cast<std::size_t>(s)];
    }
    next_source_sample += kResampleChunk;
    const int capacity = swr_get_out_samples(resampler, kResampleChunk);
    const std::size_t had = resampled.size();
    resampled.resize(had + static_cast<std::size_t>(std::max(capacity, 0)));
    auto* out_data = reinterpret_cast<std::uint8_t*>(resampled.data() + had);
    const auto* in_data = reinterpret_cast<const std::uint8_t*>(chunk.data());
    const int made = swr_convert(resampler, &out_data, capacity, &in_data, kResampleChunk);
    if (made < 0) return Failure("cannot resample the music", made);
    resampled.resize(had + static_cast<std::size_t>(made));
    return {};
  }

  // Encodes sound up to `until` samples (the encoder's rate): whole frames, and at the end the
  // part of one that is left.
  Result<void> EncodeSoundUntil(std::int64_t until, bool last) {
    const int frame_size = audio.codec->frame_size > 0 ? audio.codec->frame_size : 1024;
    while (sound_samples_sent + frame_size <= until || (last && sound_samples_sent < until)) {
      const int n =
          static_cast<int>(std::min<std::int64_t>(frame_size, until - sound_samples_sent));
      while (static_cast<int>(resampled.size()) < n) ODORI_TRY(Resample());
      const int rc = av_frame_make_writable(sound_frame);
      if (rc < 0) return Failure("out of memory", rc);
      sound_frame->nb_samples = n;
      // Mono: planar and packed floats are the same bytes.
      std::copy_n(resampled.begin(), n, reinterpret_cast<float*>(sound_frame->data[0]));
      resampled.erase(resampled.begin(), resampled.begin() + n);
      sound_frame->pts = sound_samples_sent;
      ODORI_TRY(Encode(audio, sound_frame));
      sound_samples_sent += n;
    }
    return {};
  }

  std::int64_t SoundSamplesAtFrame(std::int64_t frame) const {
    return std::llround(static_cast<double>(frame) / fps * audio.codec->sample_rate);
  }
};

MediaFileWriter::MediaFileWriter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
MediaFileWriter::~MediaFileWriter() = default;

Result<std::unique_ptr<MediaFileWriter>> MediaFileWriter::Open(const std::filesystem::path& path,
                                                               MediaContainer container, int width,
                                                               int height, double fps,
                                                               const Soundtrack* sound) {
  ODORI_CHECK(width > 0 && height > 0 && width % 2 == 0 && height % 2 == 0);
  ODORI_CHECK(fps > 0 && fps <= 120);
  QuietLibraries();
  const bool mp4 = container == MediaContainer::kMp4;
  auto impl = std::make_unique<Impl>();
  Impl& m = *impl;
  m.path = path.string();
  m.width = width;
  m.height = height;
  m.fps = fps;
  int rc = avformat_alloc_output_context2(&m.out, nullptr, mp4 ? "mp4" : "webm", m.path.c_str());
  if (rc < 0 || !m.out) return m.Failure("cannot start the file", rc);
  m.out->flags |= AVFMT_FLAG_BITEXACT;  // no library version or time in the file
  const bool global_header = (m.out->oformat->flags & AVFMT_GLOBALHEADER) != 0;

  // The pictures: H.264 (the one codec every player has) or VP9.
  const char* video_name = mp4 ? "libx264" : "libvpx-vp9";
  const AVCodec* video_codec = avcodec_find_encoder_by_name(video_name);
  if (!video_codec)
    return Fail(m.path, std::string("this FFmpeg has no ") + video_name + " encoder");
  m.video.stream = avformat_new_stream(m.out, nullptr);
  m.video.codec = avcodec_alloc_context3(video_codec);
  if (!m.video.stream || !m.video.codec) return Fail(m.path, "out of memory");
  AVCodecContext* v = m.video.codec;
  v->width = width;
  v->height = height;
  v->pix_fmt = AV_PIX_FMT_YUV420P;
  const AVRational rate = av_d2q(fps, 1000000);
  v->framerate = rate;
  v->time_base = av_inv_q(rate);
  v->gop_size = std::max(1, static_cast<int>(std::lround(2 * fps)));
  v->thread_count = 2;  // x264 stays deterministic with frame threads (the bytes repeat)
  v->flags |= AV_CODEC_FLAG_BITEXACT;
  if (global_header) v->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  AVDictionary* video_options = nullptr;
  if (mp4) {
    av_dict_set(&video_options, "preset", "veryfast", 0);
    av_dict_set(&video_options, "crf", "20", 0);
  } else {
    av_dict_set(&video_options, "deadline", "realtime", 0);
    av_dict_set(&video_options, "cpu-used", "8", 0);
    av_dict_set(&video_options, "crf", "32", 0);
    av_dict_set(&video_options, "b", "0", 0);
  }
  rc = avcodec_open2(v, video_codec, &video_options);
  av_dict_free(&video_options);
  if (rc < 0) return m.Failure(std::string("cannot open the ") + video_name + " encoder", rc);
  avcodec_parameters_from_context(m.video.stream->codecpar, v);
  m.video.stream->time_base = v->time_base;
  m.video.stream->avg_frame_rate = rate;
  m.picture = av_frame_alloc();
  m.packet = av_packet_alloc();
  if (!m.picture || !m.packet) return Fail(m.path, "out of memory");
  m.picture->format = v->pix_fmt;
  m.picture->width = width;
  m.picture->height = height;
  if ((rc = av_frame_get_buffer(m.picture, 0)) < 0) return m.Failure("out of memory", rc);
  m.to_yuv = sws_getContext(width, height, AV_PIX_FMT_RGB24, width, height, AV_PIX_FMT_YUV420P,
                            SWS_BILINEAR, nullptr, nullptr, nullptr);
  if (!m.to_yuv) return Fail(m.path, "cannot convert RGB to YUV at this size");

  // The sound: AAC or Opus, mono, at the music's own rate where the codec has it.
  if (sound) {
    if (sound->rate <= 0 || sound->samples.empty()) return Fail("music", "has no samples");
    m.has_sound = true;
    m.sound = *sound;
    const char* audio_name = mp4 ? "aac" : "libopus";
    const AVCodec* audio_codec = avcodec_find_encoder_by_name(audio_name);
    if (!audio_codec)
      return Fail(m.path, std::string("this FFmpeg has no ") + audio_name + " encoder");
    int sample_rate = 48000;
    for (const int* r = audio_codec->supported_samplerates; r && *r; ++r)
      if (*r == sound->rate) sample_rate = sound->rate;
    m.audio.stream = avformat_new_stream(m.out, nullptr);
    m.audio.codec = avcodec_alloc_context3(audio_codec);
    if (!m.audio.stream || !m.audio.codec) return Fail(m.path, "out of memory");
    AVCodecContext* a = m.audio.codec;
    a->sample_rate = sample_rate;
    a->sample_fmt = mp4 ? AV_SAMPLE_FMT_FLTP : AV_SAMPLE_FMT_FLT;
    av_channel_layout_default(&a->ch_layout, 1);
    a->bit_rate = mp4 ? 128000 : 96000;
    a->time_base = AVRational{1, sample_rate};
    a->flags |= AV_CODEC_FLAG_BITEXACT;
    if (global_header) a->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    rc = avcodec_open2(a, audio_codec, nullptr);
    if (rc < 0) return m.Failure(std::string("cannot open the ") + audio_name + " encoder", rc);
    avcodec_parameters_from_context(m.audio.stream->codecpar, a);
    m.audio.stream->time_base = a->time_base;
    AVChannelLayout mono = AV_CHANNEL_LAYOUT_MONO;
    rc = swr_alloc_set_opts2(&m.resampler, &mono, AV_SAMPLE_FMT_FLT, sample_rate, &mono,
                             AV_SAMPLE_FMT_FLT, sound->rate, 0, nullptr);
    if (rc < 0 || (rc = swr_init(m.resampler)) < 0) return m.Failure("cannot resample", rc);
    m.sound_frame = av_frame_alloc();
    if (!m.sound_frame) return Fail(m.path, "out of memory");
    m.sound_frame->format = a->sample_fmt;
    m.sound_frame->sample_rate = sample_rate;
    m.sound_frame->nb_samples = a->frame_size > 0 ? a->frame_size : 1024;
    av_channel_layout_copy(&m.sound_frame->ch_layout, &a->ch_layout);
    if ((rc = av_frame_get_buffer(m.sound_frame, 0)) < 0) return m.Failure("out of memory", rc);
    m.next_source_sample = std::llround(sound->start * sound->rate);
  }

  if (!(m.out->oformat->flags & AVFMT_NOFILE) &&
      (rc = avio_open(&m.out->pb, m.path.c_str(), AVIO_FLAG_WRITE)) < 0)
    return m.Failure("cannot write", rc);
  AVDictionary* mux_options = nullptr;
  // The index first, so that a browser plays the file before it has all of it.
  if (mp4) av_dict_set(&mux_options, "movflags", "+faststart", 0);
  rc = avformat_write_header(m.out, &mux_options);
  av_dict_free(&mux_options);
  if (rc < 0) return m.Failure("cannot write the header", rc);
  return std::unique_ptr<MediaFileWriter>(new MediaFileWriter(std::move(impl)));
}

Result<void> MediaFileWriter::Add(const Image& frame) {
  Impl& m = *impl_;
  ODORI_CHECK(frame.width == m.width && frame.height == m.height && !m.finished);
  int rc = av_frame_make_writable(m.picture);
  if (rc < 0) return m.Failure("out of memory", rc);
  const std::uint8_t* rows[1] = {frame.rgb.data()};
  const int stride[1] = {3 * frame.width};
  sws_scale(m.to_yuv, rows, stride, 0, frame.height, m.picture->data, m.picture->linesize);
  m.picture->pts = m.frames;
  ODORI_TRY(m.Encode(m.video, m.picture));
  ++m.frames;
  if (m.has_sound) ODORI_TRY(m.EncodeSoundUntil(m.SoundSamplesAtFrame(m.frames), false));
  return {};
}

Result<void> MediaFileWriter::Finish() {
  Impl& m = *impl_;
  ODORI_CHECK(!m.finished);
  if (m.has_sound) {
    ODORI_TRY(m.EncodeSoundUntil(m.SoundSamplesAtFrame(m.frames), true));
    ODORI_TRY(m.Encode(m.audio, nullptr));
  }
  ODORI_TRY(m.Encode(m.video, nullptr));
  int rc = av_write_trailer(m.out);
  if (rc < 0) return m.Failure("cannot complete the file", rc);
  if (m.out->pb && (rc = avio_closep(&m.out->pb)) < 0)
    return m.Failure("write failed (disk full?)", rc);
  m.finished = true;
  return {};
}

namespace {

// An opened input file, closed on every path.
struct InputFile {
  AVFormatContext* format = nullptr;
  ~InputFile() { avformat_close_input(&format); }
};

Result<void> OpenInput(const std::filesystem::path& path, InputFile* in) {
  QuietLibraries();
  int rc = avformat_open_input(&in->format, path.c_str(), nullptr, nullptr);
  if (rc < 0) return Fail(path.string(), "cannot open as a media file: " + AvError(rc));
  rc = avformat_find_stream_info(in->format, nullptr);
  if (rc < 0) return Fail(path.string(), "cannot read its streams: " + AvError(rc));
  return {};
}

}  // namespace

Result<std::vector<MediaStream>> ProbeMedia(const std::filesystem::path& path) {
  InputFile in;
  ODORI_TRY(OpenInput(path, &in));
  std::vector<MediaStream> streams(in.format->nb_streams);
  constexpr std::int64_t kNone = std::numeric_limits<std::int64_t>::min();
  std::vector<std::int64_t> first(streams.size(), kNone), end(streams.size(), kNone);
  for (unsigned i = 0; i < in.format->nb_streams; ++i) {
    const AVCodecParameters* p = in.format->streams[i]->codecpar;
    MediaStream& s = streams[i];
    s.kind = p->codec_type == AVMEDIA_TYPE_VIDEO   ? MediaStream::Kind::kVideo
             : p->codec_type == AVMEDIA_TYPE_AUDIO ? MediaStream::Kind::kAudio
                                                   : MediaStream::Kind::kOther;
    s.codec = avcodec_get_name(p->codec_id);
    s.width = p->width;
    s.height = p->height;
    s.sample_rate = p->sample_rate;
    s.channels = p->ch_layout.nb_channels;
  }
  AVPacket* packet = av_packet_alloc();
  if (!packet) return Fail(path.string(), "out of memory");
  int rc = 0;
  while ((rc = av_read_frame(in.format, packet)) >= 0) {
    const auto i = static_cast<std::size_t>(packet->stream_index);
    if (i < streams.size() && packet->pts != AV_NOPTS_VALUE) {
      ++streams[i].frames;
      // Priming samples before zero (AAC's) are not played.
      const std::int64_t start = std::max<std::int64_t>(packet->pts, 0);
      if (first[i] == kNone || start < first[i]) first[i] = start;
      end[i] = std::max(end[i], packet->pts + packet->duration);
    }
    av_packet_unref(packet);
  }
  av_packet_free(&packet);
  if (rc != AVERROR_EOF) return Fail(path.string(), "damaged: " + AvError(rc));
  for (std::size_t i = 0; i < streams.size(); ++i)
    if (first[i] != kNone)
      streams[i].duration =
          static_cast<double>(end[i] - first[i]) * av_q2d(in.format->streams[i]->time_base);
  return streams;
}

Result<Soundtrack> DecodeSoundtrack(const std::filesystem::path& path) {
  InputFile in;
  ODORI_TRY(OpenInput(path, &in));
  const int index = av_find_best_stream(in.format, AVMEDIA_TYPE_AUDIO, -1, -1, nullptr, 0);
  if (index < 0) return Fail(path.string(), "has no sound");
  const AVCodecParameters* p = in.format->streams[index]->codecpar;
  const AVCodec* codec = avcodec_find_decoder(p->codec_id);
  if (!codec) return Fail(path.string(), "no decoder for its sound");
  struct Decoder {
    AVCodecContext* codec = nullptr;
    SwrContext* to_mono = nullptr;
    AVPacket* packet = nullptr;
    AVFrame* frame = nullptr;
    ~Decoder() {
      avcodec_free_context(&codec);
      swr_free(&to_mono);
      av_packet_free(&packet);
      av_frame_free(&frame);
    }
  } d;
  d.codec = avcodec_alloc_context3(codec);
  d.packet = av_packet_alloc();
  d.frame = av_frame_alloc();
  if (!d.codec || !d.packet || !d.frame) return Fail(path.string(), "out of memory");
  int rc = avcodec_parameters_to_context(d.codec, p);
  if (rc >= 0) rc = avcodec_open2(d.codec, codec, nullptr);
  if (rc < 0) return Fail(path.string(), "cannot decode its sound: " + AvError(rc));
  Soundtrack out;
  out.rate = d.codec->sample_rate;
  AVChannelLayout mono = AV_CHANNEL_LAYOUT_MONO;
  rc = swr_alloc_set_opts2(&d.to_mono, &mono, AV_SAMPLE_FMT_FLT, out.rate, &d.codec->ch_layout,
                           d.codec->sample_fmt, out.rate, 0, nullptr);
  if (rc < 0 || (rc = swr_init(d.to_mono)) < 0)
    return Fail(path.string(), "cannot mix its sound down: " + AvError(rc));
  auto drain = [&]() -> Result<void> {
    for (;;) {
      int r = avcodec_receive_frame(d.codec, d.frame);
      if (r == AVERROR(EAGAIN) || r == AVERROR_EOF) return {};
      if (r < 0) return Fail(path.string(), "cannot decode its sound: " + AvError(r));
      const std::size_t had = out.samples.size();
      out.samples.resize(had + static_cast<std::size_t>(d.frame->nb_samples));
      auto* dst = reinterpret_cast<std::uint8_t*>(out.samples.data() + had);
      r = swr_convert(d.to_mono, &dst, d.frame->nb_samples,
                      const_cast<const std::uint8_t**>(d.frame->extended_data),
                      d.frame->nb_samples);
      if (r < 0) return Fail(path.string(), "cannot mix its sound down: " + AvError(r));
      out.samples.resize(had + static_cast<std::size_t>(r));
    }
  };
  while ((rc = av_read_frame(in.format, d.packet)) >= 0) {
    if (d.packet->stream_index == index) {
      rc = avcodec_send_packet(d.codec, d.packet);
      av_packet_unref(d.packet);
      if (rc < 0) return Fail(path.string(), "cannot decode its sound: " + AvError(rc));
      ODORI_TRY(drain());
    } else {
      av_packet_unref(d.packet);
    }
  }
  avcodec_send_packet(d.codec, nullptr);
  ODORI_TRY(drain());
  return out;
}

}  // namespace odori::renders
