/* What a frame shows, in words: the legend (one entry per kind of thing
 * drawn, in the colours the scene uses) and the PSPs' clearance colour
 * scale (rnd_psp_colour's own mapping, sampled), drawn into the finished
 * RGB frame like the text overlay. */
#include <math.h>
#include <string.h>

#include "render.h"

int rnd_text_scale(int width, int height)
{
  (void)width;
  /* 7 px capitals are legible up to 360 px high; larger frames (to print)
   * scale the font with their height: 2 at 720, 3 at 1080, 4 at 1440 */
  int s = (int)lround(height / 360.0);
  return s < 1 ? 1 : s;
}

/* A filled rectangle, clipped to the image. */
static void fill(unsigned char *rgb, int w, int h, int x0, int y0, int x1, int y1,
                 const unsigned char c[3])
{
  for (int y = y0 < 0 ? 0 : y0; y < y1 && y < h; y++)
    for (int x = x0 < 0 ? 0 : x0; x < x1 && x < w; x++)
      memcpy(rgb + 3 * ((size_t)y * w + x), c, 3);
}

/* The image under a panel, darkened to a third (as the overlay's). */
static void shade(unsigned char *rgb, int w, int h, int x0, int y0, int x1, int y1)
{
  for (int y = y0 < 0 ? 0 : y0; y < y1 && y < h; y++)
    for (int x = x0 < 0 ? 0 : x0; x < x1 && x < w; x++) {
      unsigned char *p = rgb + 3 * ((size_t)y * w + x);
      p[0] = (unsigned char)(p[0] / 3), p[1] = (unsigned char)(p[1] / 3),
      p[2] = (unsigned char)(p[2] / 3);
    }
}

typedef struct {
  const char *label;
  unsigned char rgb[3];
  int outline; /* 1: a hollow square (an outline in the scene) */
} entry_t;

/* The entries of what `what` says is drawn, in drawing order. */
static int entries(const rnd_legend_t *what, entry_t e[8])
{
  int n = 0;
  e[n++] = (entry_t){"ARM", {70, 110, 170}, 0};
  e[n++] = (entry_t){"TOOL POINT", {RND_TOOL_RGB}, 0};
  e[n++] = (entry_t){"TOOL PATH", {240, 130, 20}, 0};
  if (what->goal)
    e[n++] = (entry_t){"GOAL", {RND_GOAL_RGB}, 0};
  if (what->psps && what->objects) /* rnd_psp_colour: clear of every influence */
    e[n++] = (entry_t){"PSPS", {38, 191, 51}, 0};
  else if (what->psps) /* ... and with no object at all */
    e[n++] = (entry_t){"PSPS", {140, 140, 140}, 0};
  if (what->objects)
    e[n++] = (entry_t){"OBJECTS", {214, 140, 80}, 0};
  if (what->active)
    e[n++] = (entry_t){"ACTIVE SET", {RND_ACTIVE_RGB}, 1};
  if (what->via)
    e[n++] = (entry_t){"VIA-POINTS", {RND_VIA_RGB}, 0};
  return n;
}

static void legend_box(unsigned char *rgb, int w, int h, int scale,
                       const rnd_legend_t *what)
{
  static const unsigned char white[3] = {255, 255, 255}, dark[3] = {20, 20, 20};
  entry_t e[8];
  int n = entries(what, e), pad = 4 * scale, lh = 10 * scale, sw = 7 * scale;
  int tw = 0;
  for (int i = 0; i < n; i++)
    if (rnd_text_width(e[i].label, scale) > tw)
      tw = rnd_text_width(e[i].label, scale);
  int bw = pad + sw + pad + tw + pad, bh = pad + n * lh - 3 * scale + pad;
  int x0 = 0, y0 = h - bh;
  shade(rgb, w, h, x0, y0, x0 + bw, h);
  for (int i = 0; i < n; i++) {
    int y = y0 + pad + i * lh, x = x0 + pad;
    fill(rgb, w, h, x, y, x + sw, y + sw, e[i].rgb);
    if (e[i].outline)
      fill(rgb, w, h, x + 2 * scale, y + 2 * scale, x + sw - 2 * scale, y + sw - 2 * scale, dark);
    rnd_text(rgb, w, h, x + sw + pad, y, scale, white, e[i].label);
  }
}

/* The PSP colour against clearance / influence from 0 to 1, labelled. */
static void clearance_bar(unsigned char *rgb, int w, int h, int scale)
{
  static const unsigned char white[3] = {255, 255, 255};
  const char *title = "PSP CLEARANCE / INFLUENCE";
  int pad = 4 * scale, lh = 10 * scale, bar_w = 120 * scale, bar_h = 7 * scale;
  int tw = rnd_text_width(title, scale);
  int bw = pad + (tw > bar_w ? tw : bar_w) + pad + rnd_text_width("0", scale);
  int bh = pad + lh + bar_h + 3 * scale + lh - 3 * scale + pad;
  int x0 = w - bw, y0 = h - bh;
  shade(rgb, w, h, x0, y0, w, h);
  rnd_text(rgb, w, h, x0 + pad, y0 + pad, scale, white, title);
  int bx = x0 + pad, by = y0 + pad + lh;
  for (int i = 0; i < bar_w; i++) {
    float c[3];
    rnd_psp_colour(1, (i + 0.5) / bar_w, c);
    unsigned char u[3] = {(unsigned char)lroundf(255 * c[0]),
                          (unsigned char)lroundf(255 * c[1]),
                          (unsigned char)lroundf(255 * c[2])};
    fill(rgb, w, h, bx + i, by, bx + i + 1, by + bar_h, u);
  }
  int ty = by + bar_h + 3 * scale;
  static const char *const ticks[3] = {"0", "0.5", "1"};
  for (int k = 0; k < 3; k++) {
    int x = bx + k * bar_w / 2 - rnd_text_width(ticks[k], scale) / 2;
    rnd_text(rgb, w, h, x, ty, scale, white, ticks[k]);
  }
}

void rnd_legend(unsigned char *rgb, int width, int height, const rnd_legend_t *what)
{
  if (!rgb || !what || height < RND_LEGEND_MIN_HEIGHT)
    return;
  int scale = rnd_text_scale(width, height);
  legend_box(rgb, width, height, scale, what);
  if (what->objects && what->psps)
    clearance_bar(rgb, width, height, scale);
}
