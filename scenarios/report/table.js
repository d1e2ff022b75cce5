// robotarena report: the table of robots sorts (click a column's header; again to reverse)
// and filters (text in any cell, a status, a group). Plain DOM, no library; without
// JavaScript the table is still all there, in scenario order.
(() => {
  const root = document.getElementById('robots');
  if (!root) return;
  const body = root.querySelector('tbody');
  const rows = [...body.rows];
  const text = root.querySelector('input[name="filter"]');
  const status = root.querySelector('select[name="status"]');
  const group = root.querySelector('select[name="group"]');
  const shown = root.querySelector('.shown');
  const texts = rows.map(r => r.textContent.toLowerCase());
  const filter = () => {
    const words = text.value.toLowerCase().split(/\s+/).filter(w => w);
    let count = 0;
    rows.forEach((r, i) => {
      const keep = words.every(w => texts[i].includes(w))
        && (!status.value || r.dataset.status === status.value)
        && (!group || !group.value || r.dataset.group === group.value);
      r.hidden = !keep;
      count += keep ? 1 : 0;
    });
    shown.textContent = `showing ${count} of ${rows.length} robots`;
  };
  const key = (row, column, numeric) => {
    const cell = row.cells[column];
    if (!numeric) return cell.textContent.trim().toLowerCase();
    const v = parseFloat(cell.dataset.v);
    return Number.isFinite(v) ? v : null;
  };
  root.querySelectorAll('th').forEach((th, column) => {
    th.tabIndex = 0;
    th.title = 'sort by this column (again: reverse)';
    const sort = () => {
      const numeric = th.dataset.type === 'num';
      const down = th.getAttribute('aria-sort') === 'ascending';
      root.querySelectorAll('th').forEach(h => h.removeAttribute('aria-sort'));
      th.setAttribute('aria-sort', down ? 'descending' : 'ascending');
      const sign = down ? -1 : 1;
      const order = rows.map((r, i) => [key(r, column, numeric), i, r]);
      order.sort((a, b) => {
        if (a[0] === null || b[0] === null) {  // no value: always last
          return a[0] === b[0] ? a[1] - b[1] : (a[0] === null ? 1 : -1);
        }
        if (a[0] < b[0]) return -sign;
        if (a[0] > b[0]) return sign;
        return a[1] - b[1];
      });
      body.append(...order.map(o => o[2]));
    };
    th.addEventListener('click', sort);
    th.addEventListener('keydown', e => { if (e.key === 'Enter') sort(); });
  });
  [text, status, group].forEach(c => c && c.addEventListener('input', filter));
  filter();
})();
