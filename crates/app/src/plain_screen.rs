//! The kiosk's screen when there is no graphics adapter (issue 17): the "no GPU" paragraph drawn
//! with the X server's own core font, no GPU, renderer or font file needed.
//!
//! # Policy
//!
//! * Only the kiosk uses it, and only on X11 (`$DISPLAY`; the app's winit is built for X11
//!   only). Anything that fails here (no display, no font) is a reason in words, and the
//!   paragraph stays in the terminal and the log only.
//! * A window over the whole screen (override-redirect: above any window manager's panels), dark
//!   grey, the paragraph in light grey. The server's `fixed` font (6×13 pixels, built into every X
//!   server) is read back once and each of its pixels drawn as an S×S square, S the largest of
//!   1-4 at which the word-wrapped paragraph fills at most 80% of the screen's height.
//! * It stays until a key is pressed (the operator's keyboard; a visitor's tap does nothing), then
//!   the program exits with status 2 as without a kiosk.
//!
//! Units: X pixels.

use x11rb::connection::Connection;
use x11rb::protocol::Event;
use x11rb::protocol::xproto::{self, ConnectionExt as _};
use x11rb::wrapper::ConnectionExt as _;

/// The background and the text (0xRRGGBB on a true-colour screen).
const BACKGROUND: u32 = 0x20_22_26;
const TEXT: u32 = 0xe8_e8_e8;
/// The glyphs read back from the server: printable ASCII.
const FIRST: u8 = b' ';
const LAST: u8 = b'~';

/// An open X display, ready to show a paragraph.
pub struct PlainScreen {
    conn: x11rb::rust_connection::RustConnection,
    screen: usize,
}

/// Lines of at most `cols` characters, broken at spaces (a longer word is cut).
pub fn wrap(text: &str, cols: usize) -> Vec<String> {
    let cols = cols.max(1);
    let mut lines = Vec::new();
    let mut line = String::new();
    for word in text.split_whitespace() {
        let mut word = word;
        while word.chars().count() > cols {
            if !line.is_empty() {
                lines.push(std::mem::take(&mut line));
            }
            let cut = word.char_indices().nth(cols).map_or(word.len(), |(i, _)| i);
            lines.push(word[..cut].to_string());
            word = &word[cut..];
        }
        if word.is_empty() {
            continue;
        }
        if !line.is_empty() && line.chars().count() + 1 + word.chars().count() > cols {
            lines.push(std::mem::take(&mut line));
        }
        if !line.is_empty() {
            line.push(' ');
        }
        line.push_str(word);
    }
    if !line.is_empty() {
        lines.push(line);
    }
    lines
}

/// The scale (1-4) and lines of `text` on a `width`×`height` screen with `cw`×`ch` glyphs: the
/// largest scale whose lines (1.3 glyph heights apart, 90% of the width wide) fill at most 80%
/// of the height.
pub fn layout(text: &str, width: u32, height: u32, cw: u32, ch: u32) -> (u32, Vec<String>) {
    for s in (1..=4).rev() {
        let cols = (width * 9 / 10 / (cw * s).max(1)) as usize;
        let lines = wrap(text, cols);
        if lines.len() as u32 * ch * s * 13 / 10 <= height * 8 / 10 || s == 1 {
            return (s, lines);
        }
    }
    unreachable!("the loop returns at scale 1")
}

impl PlainScreen {
    /// Connect to `$DISPLAY`; `Err`: why not, in words.
    pub fn open() -> Result<Self, String> {
        if std::env::var_os("DISPLAY").is_none_or(|d| d.is_empty()) {
            return Err("no X display: DISPLAY is unset".into());
        }
        let (conn, screen) = x11rb::connect(None).map_err(|e| format!("the X display could not be opened: {e}"))?;
        Ok(PlainScreen { conn, screen })
    }

    /// Show `text` over the whole screen until a key is pressed.
    pub fn show(&self, text: &str) -> Result<(), String> {
        self.show_inner(text).map_err(|e| format!("drawing on the X display failed: {e}"))
    }

    fn show_inner(&self, text: &str) -> Result<(), Box<dyn std::error::Error>> {
        let conn = &self.conn;
        let screen = &conn.setup().roots[self.screen];
        let (width, height, depth) = (screen.width_in_pixels, screen.height_in_pixels, screen.root_depth);
        let font = conn.generate_id()?;
        conn.open_font(font, b"fixed")?.check()?;
        let metrics = conn.query_font(font)?.reply()?;
        let cw = metrics.max_bounds.character_width.max(1) as u32;
        let ascent = metrics.font_ascent.max(1) as u32;
        let ch = ascent + metrics.font_descent.max(0) as u32;
        let glyphs = self.read_glyphs(font, cw, ch, ascent, depth)?;

        let win = conn.generate_id()?;
        let aux = xproto::CreateWindowAux::new()
            .background_pixel(BACKGROUND)
            .override_redirect(1)
            .event_mask(xproto::EventMask::EXPOSURE | xproto::EventMask::KEY_PRESS);
        conn.create_window(
            depth,
            win,
            screen.root,
            0,
            0,
            width,
            height,
            0,
            xproto::WindowClass::INPUT_OUTPUT,
            screen.root_visual,
            &aux,
        )?;
        conn.change_property8(
            xproto::PropMode::REPLACE,
            win,
            xproto::AtomEnum::WM_NAME,
            xproto::AtomEnum::STRING,
            b"Foldlings: no graphics",
        )?;
        let gc = conn.generate_id()?;
        conn.create_gc(gc, win, &xproto::CreateGCAux::new().foreground(TEXT))?;
        conn.map_window(win)?;
        conn.flush()?;

        let (s, lines) = layout(text, width as u32, height as u32, cw, ch);
        let line_h = ch * s * 13 / 10;
        let top = (height as u32).saturating_sub(lines.len() as u32 * line_h) / 2;
        let left = (width as u32)
            .saturating_sub(lines.iter().map(|l| l.chars().count() as u32).max().unwrap_or(0) * cw * s)
            / 2;
        let mut squares = Vec::new();
        for (row, line) in lines.iter().enumerate() {
            for (col, c) in line.chars().enumerate() {
                let Some(g) =
                    u8::try_from(c).ok().filter(|c| (FIRST..=LAST).contains(c)).map(|c| &glyphs[(c - FIRST) as usize])
                else {
                    continue;
                };
                let (x0, y0) = (left + col as u32 * cw * s, top + row as u32 * line_h);
                for &(gx, gy) in g {
                    squares.push(xproto::Rectangle {
                        x: (x0 + gx * s) as i16,
                        y: (y0 + gy * s) as i16,
                        width: s as u16,
                        height: s as u16,
                    });
                }
            }
        }
        loop {
            match conn.wait_for_event()? {
                Event::Expose(e) if e.count == 0 => {
                    for chunk in squares.chunks(4096) {
                        conn.poly_fill_rectangle(win, gc, chunk)?;
                    }
                    // An override-redirect window gets no focus from a window manager.
                    conn.set_input_focus(xproto::InputFocus::PARENT, win, x11rb::CURRENT_TIME)?;
                    conn.flush()?;
                }
                Event::KeyPress(_) => return Ok(()),
                _ => {}
            }
        }
    }

    /// The lit pixels of each printable ASCII glyph of `font` (drawn once into a pixmap and read
    /// back), as (x, y) from the glyph's top left.
    fn read_glyphs(
        &self,
        font: xproto::Font,
        cw: u32,
        ch: u32,
        ascent: u32,
        depth: u8,
    ) -> Result<Vec<Vec<(u32, u32)>>, Box<dyn std::error::Error>> {
        let conn = &self.conn;
        let root = conn.setup().roots[self.screen].root;
        let all: Vec<u8> = (FIRST..=LAST).collect();
        let (w, h) = (cw * all.len() as u32, ch);
        let pix = conn.generate_id()?;
        conn.create_pixmap(depth, pix, root, w as u16, h as u16)?;
        let gc = conn.generate_id()?;
        // A new pixmap's contents are undefined: clear it to 0, then draw the glyphs lit.
        conn.create_gc(gc, pix, &xproto::CreateGCAux::new().foreground(0).background(0).font(font))?;
        conn.poly_fill_rectangle(pix, gc, &[xproto::Rectangle { x: 0, y: 0, width: w as u16, height: h as u16 }])?;
        conn.change_gc(gc, &xproto::ChangeGCAux::new().foreground(0xff_ff_ff))?;
        conn.image_text8(pix, gc, 0, ascent as i16, &all)?;
        let img = conn.get_image(xproto::ImageFormat::Z_PIXMAP, pix, 0, 0, w as u16, h as u16, !0)?.reply()?;
        conn.free_pixmap(pix)?;
        conn.free_gc(gc)?;
        let format = conn
            .setup()
            .pixmap_formats
            .iter()
            .find(|f| f.depth == img.depth)
            .ok_or("no pixmap format for the screen's depth")?;
        let bpp = format.bits_per_pixel as usize;
        if !bpp.is_multiple_of(8) || bpp == 0 {
            return Err(format!("{bpp} bits a pixel is not handled").into());
        }
        let pad = format.scanline_pad as usize;
        let stride = (w as usize * bpp).div_ceil(pad) * pad / 8;
        let bytes = bpp / 8;
        let lit = |x: u32, y: u32| {
            let at = y as usize * stride + x as usize * bytes;
            img.data.get(at..at + bytes).is_some_and(|p| p.iter().any(|&b| b != 0))
        };
        Ok((0..all.len() as u32)
            .map(|i| (0..ch).flat_map(|y| (0..cw).map(move |x| (x, y))).filter(|&(x, y)| lit(i * cw + x, y)).collect())
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrapping_keeps_every_word_and_the_width() {
        let text = "foldlings: the app cannot start: no graphics adapter could be opened. Tried Vulkan (no adapter); OpenGL/GLES (EGL) (no adapter).";
        let letters = |s: &str| s.chars().filter(|c| !c.is_whitespace()).collect::<String>();
        for cols in [5, 10, 17, 40, 200] {
            let lines = wrap(text, cols);
            assert!(lines.iter().all(|l| l.chars().count() <= cols), "no line longer than {cols}: {lines:?}");
            assert_eq!(letters(&lines.concat()), letters(text), "every letter, in order, at {cols} columns");
            // Words no longer than a line ("OpenGL/GLES" is 11) are not cut.
            if cols >= 11 {
                assert_eq!(
                    lines.join(" ").split_whitespace().collect::<Vec<_>>(),
                    text.split_whitespace().collect::<Vec<_>>(),
                    "every word whole, in order, at {cols} columns"
                );
            }
        }
        assert_eq!(wrap("abcdefghij", 4), ["abcd", "efgh", "ij"], "a word longer than a line is cut");
    }

    #[test]
    fn the_largest_scale_that_fits_is_chosen() {
        let text = "word ".repeat(140);
        // 1280x800, 6x13 glyphs: at scale 4 a line holds 48 columns (9 words), 16 lines of
        // 4*13*1.3 px = 1081 px: too tall for 640 px; at 3, 64 columns (13 words), 11 lines: 557 px.
        let (s, lines) = layout(&text, 1280, 800, 6, 13);
        assert_eq!(s, 3, "scale 3 fits 80% of 800 px, 4 does not ({} lines)", lines.len());
        assert!(lines.len() as u32 * 13 * s * 13 / 10 <= 640, "the lines fit: {}", lines.len());
        let (s, _) = layout("short", 1280, 800, 6, 13);
        assert_eq!(s, 4, "a short text is drawn at the largest scale");
        let (s, _) = layout(&"word ".repeat(5000), 640, 480, 6, 13);
        assert_eq!(s, 1, "a text too long for any scale is drawn at 1");
    }
}
