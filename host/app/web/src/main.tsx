// The dashboard's shell: the navigation, the login form when phenorigd asks for a token, and
// the page the URL names.
import { render } from 'preact';
import { useEffect, useState } from 'preact/hooks';
import { ApiError, get, setToken, whenUnauthorized } from './api';
import { link, useRoute } from './router';
import { RigPage } from './pages/rig';
import { PlantsPage } from './pages/plants';
import { PlantPage } from './pages/plant';
import { GenotypesPage } from './pages/genotypes';
import { SchedulesPage } from './pages/schedules';
import './style.css';

const PAGES: [string, string][] = [
  ['rig', 'Rig'],
  ['plants', 'Plants'],
  ['genotypes', 'Genotypes'],
  ['schedules', 'Schedules'],
];

function Login({ refused, onDone }: { refused: boolean; onDone: () => void }) {
  const [value, setValue] = useState('');
  const [error, setError] = useState(refused ? 'phenorigd needs its API token' : '');
  const submit = async (e: Event) => {
    e.preventDefault();
    setToken(value.trim());
    try {
      await get('/api/status');
      onDone();
    } catch (err) {
      setToken('');
      setError(err instanceof ApiError && err.status === 401 ? 'the token was refused' : (err as Error).message);
    }
  };
  return (
    <form class="login card" onSubmit={submit}>
      <h2>Sign in to phenorigd</h2>
      <label>
        API token <input type="password" autocomplete="current-password" value={value} onInput={(e) => setValue(e.currentTarget.value)} />
      </label>
      <button type="submit">Sign in</button>
      {error && <p class="error" role="alert">{error}</p>}
    </form>
  );
}

function App() {
  const route = useRoute();
  const [auth, setAuth] = useState<'checking' | 'ok' | 'needed'>('checking');
  useEffect(() => {
    whenUnauthorized(() => setAuth('needed'));
    get('/api/status').then(
      () => setAuth('ok'),
      (e) => setAuth(e instanceof ApiError && e.status === 401 ? 'needed' : 'ok'),
    );
  }, []);
  const active = route.page === 'plant' ? 'plants' : route.page;
  return (
    <>
      <header>
        <strong>phenorig</strong>
        <nav>
          {PAGES.map(([page, title]) => (
            <a href={link(page)} class={active === page ? 'active' : ''}>
              {title}
            </a>
          ))}
        </nav>
      </header>
      <main>
        {auth === 'needed' && <Login refused={true} onDone={() => setAuth('ok')} />}
        {auth === 'ok' && route.page === 'rig' && <RigPage />}
        {auth === 'ok' && route.page === 'plants' && <PlantsPage />}
        {auth === 'ok' && route.page === 'plant' && <PlantPage id={route.arg} />}
        {auth === 'ok' && route.page === 'genotypes' && <GenotypesPage />}
        {auth === 'ok' && route.page === 'schedules' && <SchedulesPage />}
      </main>
    </>
  );
}

render(<App />, document.getElementById('app')!);
