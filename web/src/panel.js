// HTML overlay: one row per joint (name, value, bar within [lower, upper]),
// the status line, the wrench and the model's warnings.

const DEG = 180 / Math.PI;

function el(tag, cls, text) {
  const e = document.createElement(tag);
  if (cls) e.className = cls;
  if (text !== undefined) e.textContent = text;
  return e;
}

const fmt = (x, d = 3) => (Number.isFinite(x) ? x.toFixed(d) : '—');

export class JointPanel {
  constructor(model) {
    this.model = model;
    document.getElementById('model-name').textContent = `HapticTwin — ${model.name ?? 'twin'}`;
    const tbody = document.querySelector('#joints tbody');
    tbody.replaceChildren();
    this.rows = model.joints.map((j) => {
      const tr = el('tr', 'joint');
      tr.dataset.jointRow = j.name;
      tr.append(el('td', 'name', j.name));

      const tdVal = el('td', 'value');
      const val = el('span', 'val', '—');
      val.dataset.joint = j.name;
      val.dataset.value = '';
      const alt = el('span', 'alt', '');
      tdVal.append(val, alt);
      tr.append(tdVal);

      const tdRange = el('td', 'range');
      const bounded = Number.isFinite(j.lower) && Number.isFinite(j.upper) && j.upper > j.lower;
      let marker = null;
      if (bounded) {
        const bar = el('div', 'bar');
        bar.title = `${fmt(j.lower)} … ${fmt(j.upper)} ${j.unit ?? ''}`;
        marker = el('div', 'marker');
        bar.append(marker);
        tdRange.append(el('span', 'lim lo', fmt(j.lower, 2)), bar, el('span', 'lim hi', fmt(j.upper, 2)));
      } else {
        tdRange.append(el('span', 'lim', j.type === 'continuous' ? 'continuous' : 'unbounded'));
      }
      tr.append(tdRange);
      tbody.append(tr);
      return { joint: j, tr, val, alt, marker, bounded, q: NaN, limit: 0 };
    });

    const ul = document.getElementById('warnings');
    ul.replaceChildren(...(model.warnings ?? []).map((w) => el('li', null, w)));
    this.wrenchEl = document.getElementById('wrench');
  }

  /** Shows q and limit flags of one state. */
  update(state) {
    const { q, limit } = state;
    this.rows.forEach((r, i) => {
      const v = q[i];
      if (v !== r.q) {
        r.q = v;
        r.val.dataset.value = String(v);
        const unit = r.joint.unit ?? (r.joint.type === 'prismatic' ? 'm' : 'rad');
        r.val.textContent = `${fmt(v)} ${unit}`;
        r.alt.textContent = unit === 'rad' ? `${fmt(v * DEG, 1)}°` : unit === 'm' ? `${fmt(v * 1000, 1)} mm` : '';
        if (r.marker) {
          const f = (v - r.joint.lower) / (r.joint.upper - r.joint.lower);
          r.marker.style.left = `${(Math.min(1, Math.max(0, f)) * 100).toFixed(2)}%`;
        }
      }
      const l = Array.isArray(limit) ? Math.sign(limit[i] || 0) : 0;
      if (l !== r.limit) {
        r.limit = l;
        r.tr.classList.toggle('at-lower', l < 0);
        r.tr.classList.toggle('at-upper', l > 0);
      }
    });
    const w = state.wrench_E_R;
    if (Array.isArray(w) && w.length >= 6) {
      const f = Math.hypot(w[0], w[1], w[2]), m = Math.hypot(w[3], w[4], w[5]);
      this.wrenchEl.textContent = `operator wrench at E: |f| = ${fmt(f, 1)} N, |m| = ${fmt(m, 2)} N m`;
    }
  }
}

export function setStatus(text, cls) {
  const s = document.getElementById('status');
  s.textContent = text;
  s.className = `status ${cls ?? ''}`;
}
