/* PNG output (and input for the tests) with libpng. */
#include <png.h>
#include <stdlib.h>

#include "render.h"

firas_status_t rnd_png_write_stream(FILE *f, int width, int height,
                                    const unsigned char *rgb)
{
  if (!f || !rgb || width <= 0 || height <= 0)
    return FIRAS_ERR_INVALID_ARG;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
  if (!png)
    return FIRAS_ERR_NOMEM;
  png_infop info = png_create_info_struct(png);
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return FIRAS_ERR_IO;
  }
  png_init_io(png, f);
  /* Level 3 with the sub filter: most of level 6's size at a fraction of
   * its time; the same bytes for the same pixels. */
  png_set_compression_level(png, 3);
  png_set_filter(png, 0, PNG_FILTER_SUB);
  png_set_IHDR(png, info, (png_uint_32)width, (png_uint_32)height, 8,
               PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < height; y++)
    png_write_row(png, (png_const_bytep)(rgb + (size_t)3 * width * y));
  png_write_end(png, NULL);
  png_destroy_write_struct(&png, &info);
  return FIRAS_OK;
}

firas_status_t rnd_png_write(const char *path, int width, int height,
                             const unsigned char *rgb)
{
  if (!path || !rgb || width <= 0 || height <= 0)
    return FIRAS_ERR_INVALID_ARG;
  FILE *f = fopen(path, "wb");
  if (!f)
    return FIRAS_ERR_IO;
  firas_status_t st = rnd_png_write_stream(f, width, height, rgb);
  if (fclose(f) != 0 && st == FIRAS_OK)
    st = FIRAS_ERR_IO;
  return st;
}

firas_status_t rnd_png_read(const char *path, int *width, int *height,
                            unsigned char **rgb)
{
  if (!path || !width || !height || !rgb)
    return FIRAS_ERR_INVALID_ARG;
  png_image img = {.version = PNG_IMAGE_VERSION};
  if (!png_image_begin_read_from_file(&img, path))
    return FIRAS_ERR_IO;
  img.format = PNG_FORMAT_RGB;
  unsigned char *buf = malloc(PNG_IMAGE_SIZE(img));
  if (!buf) {
    png_image_free(&img);
    return FIRAS_ERR_NOMEM;
  }
  if (!png_image_finish_read(&img, NULL, buf, 0, NULL)) {
    free(buf);
    png_image_free(&img);
    return FIRAS_ERR_IO;
  }
  *width = (int)img.width;
  *height = (int)img.height;
  *rgb = buf;
  return FIRAS_OK;
}
