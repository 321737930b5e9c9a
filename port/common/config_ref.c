/*
 * docs/config.md, generated from the field table, tl_config_default and
 * tl_config_check, so the reference cannot drift from the code: a test
 * (test/port/common/check_config_units.c) fails when the committed file
 * differs from what this writes.
 */
#include "travlearn/config_file.h"

#include <stdio.h>
#include <string.h>

static const char *scale_text(tl_config_unit_t unit)
{
    switch (unit) {
    case TL_UNIT_PX: return "x 1";
    case TL_UNIT_PX_MILLI: return "x 1000 (px to thousandths)";
    case TL_UNIT_LENGTH_MM: return "x 1000 (m to mm)";
    case TL_UNIT_ANGLE: return "x 8192 / 45 (deg to 65536 per turn)";
    case TL_UNIT_COUNT: return "x 1";
    case TL_UNIT_FLAG: return "0 or 1";
    case TL_UNIT_Q20: return "x 1048576 (Q20)";
    case TL_UNIT_Q16: return "x 65536 (Q16)";
    case TL_UNIT_PERMILLE: return "x 1000 (per mille)";
    case TL_UNIT_W256: return "x 256 (256 = 1.0)";
    default: return "";
    }
}

static const char *unit_text(tl_config_unit_t unit)
{
    switch (unit) {
    case TL_UNIT_PX: return "px, whole";
    case TL_UNIT_PX_MILLI: return "px";
    case TL_UNIT_LENGTH_MM: return "m, cm or mm";
    case TL_UNIT_ANGLE: return "deg";
    case TL_UNIT_COUNT: return "whole number";
    case TL_UNIT_FLAG: return "0 or 1";
    default: return "plain number";
    }
}

static const char intro[] =
    "# Config reference\n"
    "\n"
    "<!-- Generated: do not edit. `build/test/port/common/check_config_units --write-reference\n"
    "     docs/config.md` writes it from the field table (port/common/config_table.c),\n"
    "     tl_config_default and tl_config_check; check_config_units fails when it is out of\n"
    "     date. -->\n"
    "\n"
    "`--config FILE` (`travlearn replay`, `travlearn eval`) reads one `key = value` per line,\n"
    "`#` starts a comment, and the settings apply on top of the log's recorded config, so a\n"
    "file holds just what it changes:\n"
    "\n"
    "```\n"
    "# study: a camera mounted higher, looking further down, a looser match\n"
    "cam_height = 1.15 m\n"
    "cam_pitch = 12.5 deg\n"
    "match_distance = 2.0\n"
    "```\n"
    "\n"
    "## Units and the exact conversion\n"
    "\n"
    "The core works in integers (millimetres, binary angles, fixed point). Each value is\n"
    "converted to the core's integer as `raw = value x scale` (the scale of each field is in\n"
    "the table below), computed exactly on the decimal digits (at most 9 decimals) and rounded\n"
    "to the nearest integer, ties away from zero: no floating point, the same bits on every\n"
    "machine.\n"
    "\n"
    "- **Lengths** take a unit, `m`, `cm` or `mm` (`1.15 m`, `115 cm`, `1150 mm` are the same),\n"
    "  and are kept in millimetres.\n"
    "- **Angles** take `deg` and are kept as binary angles (65536 per turn): `10 deg` is\n"
    "  round(10 x 8192 / 45) = 1820. Negative angles wrap (`-10 deg` is 63716).\n"
    "- A length or an angle **without its unit is refused**, naming the unit to use\n"
    "  (`cam_pitch = 10`: \"needs a unit: deg\"), and so is a unit on a plain number.\n"
    "- **Pixels** are numbers with an optional `px`; sizes and windows are whole pixels, the\n"
    "  intrinsics are kept in thousandths of a pixel.\n"
    "- **Ratios, distances and weights** are plain numbers: `purity = 0.95`,\n"
    "  `match_distance = 1.0` (a feature distance; two histograms that share no bin are 2.0\n"
    "  apart), `w_texture = 0` (off). **Counts** are whole numbers, **flags** 0 or 1.\n"
    "- A value outside the range (below) is an error that names the line, the key and the\n"
    "  allowed range in the key's units. The ranges are `tl_config_check`'s, with every other\n"
    "  field at its default; `window` must also fit the image, and at least one of the four\n"
    "  weights must be above 0.\n"
    "- The integer fields' names (`cam_height_mm`) are what logs record (`travlearn info` shows\n"
    "  both); in a config file they are refused with the key to use instead.\n"
    "\n"
    "travlearn writes configs (`tl_config_file_write`, `travlearn info`) with the shortest\n"
    "decimal that reads back to the same integer, so a config written and read back is the\n"
    "same config, bit for bit (tested for every default, every value a valid config holds in\n"
    "the fields of 16-bit range, and a spread over the others).\n"
    "\n"
    "## Fields\n"
    "\n"
    "| key | unit | default | range | log field, raw = value x scale | what it does |\n"
    "| --- | --- | --- | --- | --- | --- |\n";

int tl_config_reference_write(FILE *fp)
{
    tl_config_t def;
    size_t i;
    tl_config_default(&def);
    fputs(intro, fp);
    for (i = 0; i < tl_config_field_count; i++) {
        const tl_config_field_t *f = &tl_config_fields[i];
        char v[48], range[112];
        if (!f->key)
            continue;
        tl_config_field_format(&def, f, v, sizeof v);
        tl_config_field_range_text(&def, f, range, sizeof range);
        fprintf(fp, "| `%s` | %s | %s | %s | `%s` %s | %s |\n", f->key, unit_text(f->unit), v,
                range, f->name, scale_text(f->unit), f->doc);
    }
    fputs("\n## The defaults, as a config file\n\n```\n", fp);
    tl_config_print(fp, &def, "", 0);
    fputs("```\n", fp);
    return ferror(fp) ? -1 : 0;
}
