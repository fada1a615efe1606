// Pages live in the URL's hash (#/plants/P001), so phenorigd serves one index.html for all of
// them and a reload or a shared link opens the same page.
import { useEffect, useState } from 'preact/hooks';

export interface Route {
  page: string;
  arg: string;
}

export function parseRoute(hash: string): Route {
  const parts = hash.replace(/^#\/?/, '').split('/');
  return { page: parts[0] || 'rig', arg: decodeURIComponent(parts.slice(1).join('/')) };
}

export function useRoute(): Route {
  const [route, setRoute] = useState(parseRoute(location.hash));
  useEffect(() => {
    const update = () => setRoute(parseRoute(location.hash));
    addEventListener('hashchange', update);
    return () => removeEventListener('hashchange', update);
  }, []);
  return route;
}

export function link(page: string, arg?: string): string {
  return `#/${page}${arg ? '/' + encodeURIComponent(arg) : ''}`;
}
