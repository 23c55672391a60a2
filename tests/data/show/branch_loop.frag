varying vec3 point_color;
varying vec4 point_position;
varying vec3 normal_vector;
uniform vec3 light_position;

void main()
{
    vec3 N = normalize( normal_vector );
    vec3 L = normalize( light_position - point_position.xyz );
    float dd = dot( N, L );
    float shade = 0.0;
    if ( dd > 0.0 )
    {
        shade = dd * 0.5;
        shade = shade + 0.25;
    }
    float sum = 0.0;
    for ( int i = 0; i < 4; i++ )
    {
        sum += shade * float( i + 1 );
    }
    gl_FragColor = vec4( point_color * sum, 1.0 );
}
